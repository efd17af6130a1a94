// Conversions between g2o's vertex, measurement and information conventions
// and lieslam's groups and tangent order (docs/CONVENTIONS.md "g2o
// information"), shared by the pose-graph problem and its initializations.
#ifndef LIESLAM_IO_G2O_LIE_H_
#define LIESLAM_IO_G2O_LIE_H_

#include <Eigen/Core>

#include "lieslam/io/g2o.h"
#include "lieslam/lie/se2.h"
#include "lieslam/lie/se3.h"

namespace lieslam {

// kG2o: g2o's cost to second order (the default); kLie: the file's matrix
// applied to lieslam's error with blocks reordered (GTSAM, Ceres's example).
enum class InformationSemantics { kG2o, kLie };

// g2o's x y theta.
SE2d SE2FromG2o(const Eigen::VectorXd& v);
Eigen::VectorXd G2oFromSE2(const SE2d& x);
// g2o's x y z qx qy qz qw. The reader has normalized the quaternion; taking
// it as is keeps a FIX vertex bit-identical from input to output.
SE3d SE3FromG2o(const Eigen::VectorXd& v);
Eigen::VectorXd G2oFromSE3(const SE3d& x);

// g2o's error vector g relates to lieslam's error e to first order by
// g = P e (up to a sign that the quadratic form does not see), so
// Lambda_lie = P^T Lambda_g2o P.
//   SE(2): g = [x, y, theta], e = [theta, rho]: P permutes.
//   SE(3): g = [t, q_vec] with q_vec = phi / 2 to first order, e = [phi, rho]:
//          P = [[0, I], [I/2, 0]] (g2o semantics) or [[0, I], [I, 0]] (lie).
Eigen::Matrix3d SE2InformationToLie(const Eigen::MatrixXd& information);
Eigen::Matrix<double, 6, 6> SE3InformationToLie(
    const Eigen::MatrixXd& information, InformationSemantics semantics);

// The PARAMS_SE3OFFSET pose `offset_id`; the identity if there is none.
SE3d OffsetPose(const G2oGraph& graph, int offset_id);

// EDGE_SE3_PRIOR: g2o's error is that of Z^{-1} X O, so lieslam uses a prior
// on X with mean Z O^{-1}, whose error is Ad(O^{-1}) times g2o's.
SE3d SE3PriorMean(const G2oGraph& graph, const G2oEdge& prior);
Eigen::Matrix<double, 6, 6> SE3PriorInformation(const G2oGraph& graph,
                                                const G2oEdge& prior,
                                                InformationSemantics semantics);

}  // namespace lieslam

#endif  // LIESLAM_IO_G2O_LIE_H_
