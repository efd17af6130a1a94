// Reader and writer of g2o graph files: VERTEX_SE2, EDGE_SE2,
// VERTEX_SE3:QUAT, EDGE_SE3:QUAT, FIX, EDGE_PRIOR_SE2, EDGE_SE3_PRIOR,
// VERTEX_XY + EDGE_SE2_XY, VERTEX_TRACKXYZ + EDGE_SE3_TRACKXYZ and
// PARAMS_SE3OFFSET.
//
// The graph holds the file's values in the file's own conventions (g2o's
// field order, g2o's information over g2o's error); the conversion to
// lieslam's tangent order and cost is done once, in pose_graph.cc (see
// docs/CONVENTIONS.md "g2o information"). Writing a graph read from a file
// reproduces every tag, id, measurement, information matrix and FIX, with
// %.17g so that doubles round-trip exactly.
//
// Every defect of the input is an InputError "FILE:LINE: what is wrong".
#ifndef LIESLAM_IO_G2O_H_
#define LIESLAM_IO_G2O_H_

#include <Eigen/Core>
#include <iosfwd>
#include <string>
#include <vector>

namespace lieslam {

enum class G2oVertexType { kSE2, kSE3Quat, kXY, kTrackXYZ };
enum class G2oEdgeType {
  kSE2,          // EDGE_SE2 i j dx dy dth I(3x3)
  kSE3Quat,      // EDGE_SE3:QUAT i j x y z qx qy qz qw I(6x6)
  kPriorSE2,     // EDGE_PRIOR_SE2 i x y th I(3x3)
  kSE3Prior,     // EDGE_SE3_PRIOR i offset_id x y z qx qy qz qw I(6x6)
  kSE2XY,        // EDGE_SE2_XY pose point x y I(2x2)
  kSE3TrackXYZ,  // EDGE_SE3_TRACKXYZ pose point offset_id x y z I(3x3)
};

const char* G2oTag(G2oVertexType type);
const char* G2oTag(G2oEdgeType type);
bool IsPose(G2oVertexType type);

struct G2oVertex {
  G2oVertexType type;
  int id;
  // SE2: x y theta; SE3:QUAT: x y z qx qy qz qw (unit quaternion); XY: x y;
  // TRACKXYZ: x y z.
  Eigen::VectorXd estimate;
  // Line of the VERTEX line; 0 for a vertex that the file only names in
  // edges (a file without vertex lines).
  int line = 0;
};

struct G2oEdge {
  G2oEdgeType type;
  // The vertices in the file's order (one for priors, two otherwise).
  std::vector<int> vertices;
  // PARAMS_SE3OFFSET id of EDGE_SE3_PRIOR and EDGE_SE3_TRACKXYZ, else -1.
  int offset_id = -1;
  // As written in the file (SE2: dx dy dth; SE3: x y z qx qy qz qw with a
  // unit quaternion; points: x y [z]).
  Eigen::VectorXd measurement;
  // The norm of the file's quaternion before renormalization (SE3 edges; 1
  // otherwise): SE-Sync builds its rotations from the raw quaternion.
  double quaternion_norm = 1.0;
  // Full symmetric information in g2o's order of the error.
  Eigen::MatrixXd information;
  int line = 0;
};

struct G2oOffset {
  int id;
  // x y z qx qy qz qw (unit quaternion).
  Eigen::Matrix<double, 7, 1> offset;
  int line = 0;
};

struct G2oGraph {
  std::string path;
  std::vector<G2oOffset> offsets;
  std::vector<G2oVertex> vertices;  // file order
  std::vector<int> fixed;           // ids of FIX lines, file order
  std::vector<G2oEdge> edges;       // file order
  // True if the file had VERTEX lines; otherwise the vertices were created
  // from the edges and have no estimate until one is computed.
  bool has_vertex_lines = false;
};

struct G2oReadOptions {
  // Skip lines with unknown tags (warn once per tag) instead of failing.
  bool ignore_unknown_tags = false;
  // Project information matrices that are not symmetric positive definite
  // onto SPD matrices by clamping their eigenvalues, instead of failing.
  bool repair_information = false;
  // Keep an EDGE_SE2 or EDGE_SE3:QUAT information matrix that is not
  // positive definite when its rotation and translation blocks are: SE-Sync's
  // isotropic weights (lieslam/pgo/certification.h), which the certificate
  // and pgo's isotropic information use, need only those blocks. One warning
  // counts such edges; others still fail. repair_information, when also set,
  // repairs them instead.
  bool accept_block_positive_definite = false;
};

// Reads `path`; throws InputError on any defect. Warnings (ignored tags,
// repaired or accepted matrices) are appended to `warnings`.
G2oGraph ReadG2o(const std::string& path, const G2oReadOptions& options,
                 std::vector<std::string>* warnings);
// The same from a stream; `path` names it in messages (the fuzz target's
// entry point).
G2oGraph ReadG2o(std::istream& in, const std::string& path,
                 const G2oReadOptions& options,
                 std::vector<std::string>* warnings);

// Throws the reader's InputError (FILE:LINE of the first such edge, the
// count, the remedies) if an edge's information is not symmetric positive
// definite: for graphs read with accept_block_positive_definite that go where
// the full matrix is used.
void RequirePositiveDefiniteInformation(const G2oGraph& graph);

// Writes offsets, vertices, FIX and edges, in that order (each in file
// order), every double with %.17g. Edge e with commented[e] is written as a
// "# " comment (commented: empty, or one flag per edge).
void WriteG2o(const G2oGraph& graph, std::ostream& out,
              const std::vector<bool>& commented = {});

// Vertex, offset and FIX ids must lie in 0..kMaxG2oId: real files number
// their vertices from 0, and a limit well inside int keeps id arithmetic and
// anything indexed by id sane.
constexpr int kMaxG2oId = 999999999;

// Relative tolerance of a quaternion's norm: renormalized silently within
// it, an error beyond.
constexpr double kQuaternionNormTolerance = 1e-3;

}  // namespace lieslam

#endif  // LIESLAM_IO_G2O_H_
