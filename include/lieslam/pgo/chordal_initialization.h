// Chordal initialization of 2D and 3D pose graphs (Carlone et al.,
// "Initialization techniques for 3D SLAM: a survey on rotation estimation and
// its use in pose graph optimization", ICRA 2015): rotations first, by linear
// least squares over the chordal relaxation of the relative-rotation
// measurements, each result projected onto SO(2) / SO(3); then translations by
// linear least squares with the rotations fixed; then point landmarks from
// their first observation. Both linear problems are solved by sparse Cholesky
// (Eigen's SimplicialLDLT).
//
// Rotations. For an edge i -> j with measured rotation Z (R_j = R_i Z when
// exact) the relaxed residual is R_j - R_i Z over unconstrained 3x3 (2x2)
// matrices, with squared Frobenius norm ||R_j - R_i Z||_F^2 = 4 (1 - cos theta)
// ~ 2 theta^2 for a rotation error theta. Each edge is weighted by the
// isotropic information kappa = d / trace(Omega^{-1}) of the rotation block
// Omega (d x d, over lieslam's phi; docs/CONVENTIONS.md "g2o information"):
// the isotropic Gaussian closest to Omega in information divergence (as
// SE-Sync reads g2o files); in 2D Omega is a scalar and kappa = Omega.
// In 3D the rows decouple: row r of R_j equals row r of R_i times Z, so with
// x^r = R(r, :)^T the residual is x_j^r - Z^T x_i^r, and the three rows share
// one 3n x 3n system (three right-hand sides). In 2D, R = [[c, -s], [s, c]]
// and rotations commute, so x = (c, s) satisfies x_j = Z x_i (two unknowns
// per pose). A prior with mean M adds the residual R_i - M.
//
// Translations. With the rotations R fixed, an edge gives the linear residual
// t_j - t_i - R_i t_ij; g2o's translation error is (R_i R_Z)^T times it, so
// its information there is W = (R_i R_Z) A (R_i R_Z)^T with A the translation
// block of the information. A prior with mean (M, m) adds t_i - m with
// information R_i A R_i^T.
//
// Gauge: vertices marked constant keep their estimate and enter the right-hand
// sides; priors anchor their component. A set of poses linked to no constant
// vertex or prior by pose-pose edges and priors (possible only through
// landmarks) holds its lowest-id pose at its current estimate.
#ifndef LIESLAM_PGO_CHORDAL_INITIALIZATION_H_
#define LIESLAM_PGO_CHORDAL_INITIALIZATION_H_

#include <Eigen/Core>

#include <string>
#include <vector>

#include "lieslam/io/g2o.h"
#include "lieslam/io/g2o_lie.h"

namespace lieslam {

// Overwrites the estimate of every vertex of `graph` whose entry of
// `constant` (indexed like graph->vertices) is false. `semantics` selects the
// conversion of SE(3) information (it scales every rotation weight alike, so
// only priors mixed with edges see it). Appends one line per held pose set to
// `notes`.
void InitializeChordal(const std::vector<bool>& constant,
                       InformationSemantics semantics, G2oGraph* graph,
                       std::vector<std::string>* notes);

// The rotation of SO(d) nearest in the Frobenius norm to the d x d matrix a
// (d = 2 or 3), the projection of every chordal relaxation: U diag(1, ..,
// det(U V^T)) V^T of a = U S V^T; in 2D, with a = [p -q; q p] + [u v; v -u],
// the rotation of angle atan2(q, p). Returned in a 3 x 3, the identity
// outside the d x d block.
Eigen::Matrix3d NearestRotation(const Eigen::MatrixXd& a);

}  // namespace lieslam

#endif  // LIESLAM_PGO_CHORDAL_INITIALIZATION_H_
