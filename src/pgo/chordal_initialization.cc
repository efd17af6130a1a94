#include "lieslam/pgo/chordal_initialization.h"

#include <Eigen/Geometry>
#include <Eigen/SVD>
#include <Eigen/SparseCholesky>
#include <Eigen/SparseCore>
#include <cmath>
#include <map>
#include <stdexcept>
#include <string>
#include <vector>

#include "src/pgo/disjoint_sets.h"

namespace lieslam {
namespace {

// Normal equations H X = B of a linear least-squares problem over `blocks`
// unknown blocks of kDim rows each (X has `columns` right-hand sides), built
// from residuals with a kDim x kDim information W.
template <int kDim>
class NormalEquations {
 public:
  using Square = Eigen::Matrix<double, kDim, kDim>;
  using Block = Eigen::Matrix<double, kDim, Eigen::Dynamic>;

  NormalEquations(int blocks, int columns)
      : blocks_(blocks), rhs_(Eigen::MatrixXd::Zero(kDim * blocks, columns)) {}

  // The residual x_j - A x_i - c. A negative index marks a known block, whose
  // value (x_i or x_j) is then used; both known: nothing to add. For
  // 0.5 r^T W r the stationarity conditions are
  //   W (x_j - A x_i) = W c,   A^T W (A x_i - x_j) = -A^T W c.
  void AddRelative(int i, int j, const Square& a, const Square& w,
                   const Block& c, const Block& x_i, const Block& x_j) {
    if (i < 0 && j < 0) return;
    if (i >= 0 && j >= 0) {
      AddBlock(j, j, w);
      AddBlock(i, i, a.transpose() * w * a);
      AddBlock(i, j, -a.transpose() * w);
      AddBlock(j, i, -w * a);
      rhs_.middleRows<kDim>(kDim * j) += w * c;
      rhs_.middleRows<kDim>(kDim * i) -= a.transpose() * w * c;
    } else if (j >= 0) {
      AddBlock(j, j, w);
      rhs_.middleRows<kDim>(kDim * j) += w * (a * x_i + c);
    } else {
      AddBlock(i, i, a.transpose() * w * a);
      rhs_.middleRows<kDim>(kDim * i) += a.transpose() * w * (x_j - c);
    }
  }

  // The residual x_i - m.
  void AddUnary(int i, const Square& w, const Block& m) {
    AddBlock(i, i, w);
    rhs_.middleRows<kDim>(kDim * i) += w * m;
  }

  // Solves by sparse LDL^T. H is positive definite when every unknown block
  // is linked to a known block or a unary residual (the caller ensures it);
  // `path` names the graph in the error of a numerically singular H.
  Eigen::MatrixXd Solve(const std::string& path) const {
    Eigen::SparseMatrix<double> h(kDim * blocks_, kDim * blocks_);
    h.setFromTriplets(triplets_.begin(), triplets_.end());
    const Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> ldlt(h);
    if (ldlt.info() != Eigen::Success) {
      throw std::runtime_error(
          path + ": chordal initialization: the linear system is singular");
    }
    return ldlt.solve(rhs_);
  }

 private:
  void AddBlock(int row, int col, const Square& m) {
    for (int r = 0; r < kDim; ++r) {
      for (int c = 0; c < kDim; ++c) {
        triplets_.emplace_back(kDim * row + r, kDim * col + c, m(r, c));
      }
    }
  }

  int blocks_;
  std::vector<Eigen::Triplet<double>> triplets_;
  Eigen::MatrixXd rhs_;
};

// A relative-pose measurement or a prior mean as rotation matrix and
// translation, with its rotation weight kappa and translation information A
// (header comment).
template <int kDim>
struct Constraint {
  Eigen::Matrix<double, kDim, kDim> rotation;
  Eigen::Matrix<double, kDim, 1> translation;
  double kappa = 0;
  Eigen::Matrix<double, kDim, kDim> translation_information;
};

// SE(2): the rotation unknowns are x = (c, s) = R e_1 and x_j = Z x_i.
struct Planar {
  static constexpr int kDim = 2;
  static constexpr int kColumns = 1;
  static constexpr G2oVertexType kVertex = G2oVertexType::kSE2;
  static constexpr G2oEdgeType kEdge = G2oEdgeType::kSE2;
  static constexpr G2oEdgeType kPrior = G2oEdgeType::kPriorSE2;
  using Square = Eigen::Matrix2d;
  using Vector = Eigen::Vector2d;
  using Block = Eigen::Matrix<double, 2, Eigen::Dynamic>;

  static Constraint<2> FromLambda(const SE2d& x, const Eigen::Matrix3d& lie) {
    // lieslam's SE(2) tangent is [theta, rho]: a scalar rotation block.
    return {x.rotation(), x.translation(), lie(0, 0),
            lie.bottomRightCorner<2, 2>()};
  }
  static Constraint<2> OfEdge(const G2oGraph&, const G2oEdge& e,
                              InformationSemantics) {
    return FromLambda(SE2FromG2o(e.measurement),
                      SE2InformationToLie(e.information));
  }
  static Constraint<2> OfPrior(const G2oGraph& g, const G2oEdge& e,
                               InformationSemantics semantics) {
    return OfEdge(g, e, semantics);
  }
  static void Read(const Eigen::VectorXd& estimate, Square* r, Vector* t) {
    const SE2d x = SE2FromG2o(estimate);
    *r = x.rotation();
    *t = x.translation();
  }
  static Eigen::VectorXd Write(const Square& r, const Vector& t) {
    return G2oFromSE2(SE2d(std::atan2(r(1, 0), r(0, 0)), t));
  }
  static Block Unknown(const Square& r) { return r.col(0); }
  static Square Map(const Square& z) { return z; }
  // The closest rotation to [[c, -s], [s, c]] is that of angle atan2(s, c).
  static Square Project(const Block& x) {
    return Eigen::Rotation2Dd(std::atan2(x(1, 0), x(0, 0))).toRotationMatrix();
  }
};

// SE(3): the rotation unknowns are the rows of R, X = R^T, and
// X_j = Z^T X_i.
struct Spatial {
  static constexpr int kDim = 3;
  static constexpr int kColumns = 3;
  static constexpr G2oVertexType kVertex = G2oVertexType::kSE3Quat;
  static constexpr G2oEdgeType kEdge = G2oEdgeType::kSE3Quat;
  static constexpr G2oEdgeType kPrior = G2oEdgeType::kSE3Prior;
  using Square = Eigen::Matrix3d;
  using Vector = Eigen::Vector3d;
  using Block = Eigen::Matrix<double, 3, Eigen::Dynamic>;
  using Matrix6 = Eigen::Matrix<double, 6, 6>;

  static Constraint<3> FromLambda(const SE3d& x, const Matrix6& lie) {
    const Square omega = lie.block<3, 3>(se3::kRot, se3::kRot);
    const double kappa = 3.0 / omega.inverse().trace();
    return {x.rotation(), x.vector(0), kappa,
            lie.block<3, 3>(se3::kTrans, se3::kTrans)};
  }
  static Constraint<3> OfEdge(const G2oGraph&, const G2oEdge& e,
                              InformationSemantics semantics) {
    return FromLambda(SE3FromG2o(e.measurement),
                      SE3InformationToLie(e.information, semantics));
  }
  static Constraint<3> OfPrior(const G2oGraph& g, const G2oEdge& e,
                               InformationSemantics semantics) {
    return FromLambda(SE3PriorMean(g, e), SE3PriorInformation(g, e, semantics));
  }
  static void Read(const Eigen::VectorXd& estimate, Square* r, Vector* t) {
    const SE3d x = SE3FromG2o(estimate);
    *r = x.rotation();
    *t = x.vector(0);
  }
  static Eigen::VectorXd Write(const Square& r, const Vector& t) {
    return G2oFromSE3(SE3d::FromUnitQuaternionAndVectors(
        Eigen::Quaterniond(r).normalized(), t));
  }
  static Block Unknown(const Square& r) { return r.transpose(); }
  static Square Map(const Square& z) { return z.transpose(); }
  // The closest rotation in Frobenius norm to M = X^T.
  static Square Project(const Block& x) {
    return NearestRotation(x.transpose());
  }
};

template <class T>
void InitializePoses(const std::vector<bool>& constant,
                     const std::map<int, int>& index_of_id,
                     InformationSemantics semantics, G2oGraph* graph,
                     std::vector<std::string>* notes) {
  using Square = typename T::Square;
  using Vector = typename T::Vector;
  using Block = typename T::Block;
  constexpr int kDim = T::kDim;
  G2oGraph& g = *graph;
  const int n = static_cast<int>(g.vertices.size());
  const auto is_pose = [&](int i) { return g.vertices[i].type == T::kVertex; };

  // Known poses: the gauge, and the lowest-id pose of each set that pose-pose
  // edges and priors do not link to the gauge.
  std::vector<bool> known = constant;
  DisjointSets sets(n);
  for (const G2oEdge& e : g.edges) {
    if (e.type == T::kEdge) {
      sets.Join(index_of_id.at(e.vertices[0]), index_of_id.at(e.vertices[1]));
    }
  }
  std::vector<bool> anchored(n, false);
  for (int i = 0; i < n; ++i) {
    if (is_pose(i) && known[i]) anchored[sets.Find(i)] = true;
  }
  for (const G2oEdge& e : g.edges) {
    if (e.type == T::kPrior) {
      anchored[sets.Find(index_of_id.at(e.vertices[0]))] = true;
    }
  }
  std::map<int, int> lowest_of_set;  // set -> its lowest-id pose
  for (int i = 0; i < n; ++i) {
    if (!is_pose(i) || anchored[sets.Find(i)]) continue;
    auto [it, inserted] = lowest_of_set.emplace(sets.Find(i), i);
    if (!inserted && g.vertices[i].id < g.vertices[it->second].id) {
      it->second = i;
    }
  }
  for (const auto& [set, lowest] : lowest_of_set) {
    known[lowest] = true;
    notes->push_back("initialization: pose " +
                     std::to_string(g.vertices[lowest].id) +
                     " is linked to the gauge only through landmarks; chordal "
                     "initialization keeps its estimate");
  }
  std::vector<int> unknown(n, -1);
  int num_unknown = 0;
  for (int i = 0; i < n; ++i) {
    if (is_pose(i) && !known[i]) unknown[i] = num_unknown++;
  }
  if (num_unknown == 0) return;

  std::vector<Square> rotation(n, Square::Identity());
  std::vector<Vector> translation(n, Vector::Zero());
  for (int i = 0; i < n; ++i) {
    if (is_pose(i)) {
      T::Read(g.vertices[i].estimate, &rotation[i], &translation[i]);
    }
  }

  // Rotations: x_j - Map(Z) x_i with weight kappa, priors x_i - Unknown(M).
  NormalEquations<kDim> rotations(num_unknown, T::kColumns);
  const Block no_offset = Block::Zero(kDim, T::kColumns);
  for (const G2oEdge& e : g.edges) {
    if (e.type == T::kEdge) {
      const int i = index_of_id.at(e.vertices[0]);
      const int j = index_of_id.at(e.vertices[1]);
      const Constraint<kDim> z = T::OfEdge(g, e, semantics);
      rotations.AddRelative(unknown[i], unknown[j], T::Map(z.rotation),
                            z.kappa * Square::Identity(), no_offset,
                            T::Unknown(rotation[i]), T::Unknown(rotation[j]));
    } else if (e.type == T::kPrior) {
      const int i = index_of_id.at(e.vertices[0]);
      if (unknown[i] < 0) continue;
      const Constraint<kDim> z = T::OfPrior(g, e, semantics);
      rotations.AddUnary(unknown[i], z.kappa * Square::Identity(),
                         T::Unknown(z.rotation));
    }
  }
  const Eigen::MatrixXd x = rotations.Solve(g.path);
  for (int i = 0; i < n; ++i) {
    if (unknown[i] >= 0) {
      rotation[i] = T::Project(x.middleRows<kDim>(kDim * unknown[i]));
    }
  }

  // Translations: t_j - t_i - R_i t_ij with information (R_i R_Z) A (...)^T,
  // priors t_i - m with information R_i A R_i^T.
  NormalEquations<kDim> translations(num_unknown, 1);
  for (const G2oEdge& e : g.edges) {
    if (e.type == T::kEdge) {
      const int i = index_of_id.at(e.vertices[0]);
      const int j = index_of_id.at(e.vertices[1]);
      const Constraint<kDim> z = T::OfEdge(g, e, semantics);
      const Square frame = rotation[i] * z.rotation;
      translations.AddRelative(
          unknown[i], unknown[j], Square::Identity(),
          frame * z.translation_information * frame.transpose(),
          rotation[i] * z.translation, translation[i], translation[j]);
    } else if (e.type == T::kPrior) {
      const int i = index_of_id.at(e.vertices[0]);
      if (unknown[i] < 0) continue;
      const Constraint<kDim> z = T::OfPrior(g, e, semantics);
      translations.AddUnary(
          unknown[i],
          rotation[i] * z.translation_information * rotation[i].transpose(),
          z.translation);
    }
  }
  const Eigen::MatrixXd t = translations.Solve(g.path);
  for (int i = 0; i < n; ++i) {
    if (unknown[i] >= 0) {
      g.vertices[i].estimate =
          T::Write(rotation[i], t.middleRows<kDim>(kDim * unknown[i]));
    }
  }
}

// Each landmark that is not constant goes where its first observation (in
// file order) puts it: p = T z (2D), p = T O z (3D, O the sensor offset).
void InitializeLandmarks(const std::vector<bool>& constant,
                         const std::map<int, int>& index_of_id,
                         G2oGraph* graph) {
  G2oGraph& g = *graph;
  std::vector<bool> placed(g.vertices.size(), false);
  for (const G2oEdge& e : g.edges) {
    if (e.type != G2oEdgeType::kSE2XY && e.type != G2oEdgeType::kSE3TrackXYZ) {
      continue;
    }
    const int pose = index_of_id.at(e.vertices[0]);
    const int point = index_of_id.at(e.vertices[1]);
    if (constant[point] || placed[point]) continue;
    placed[point] = true;
    const Eigen::VectorXd& x = g.vertices[pose].estimate;
    if (e.type == G2oEdgeType::kSE2XY) {
      g.vertices[point].estimate =
          SE2FromG2o(x).Act(Eigen::Vector2d(e.measurement));
    } else {
      g.vertices[point].estimate = (SE3FromG2o(x) * OffsetPose(g, e.offset_id))
                                       .Act(Eigen::Vector3d(e.measurement));
    }
  }
}

}  // namespace

void InitializeChordal(const std::vector<bool>& constant,
                       InformationSemantics semantics, G2oGraph* graph,
                       std::vector<std::string>* notes) {
  std::map<int, int> index_of_id;
  for (size_t i = 0; i < graph->vertices.size(); ++i) {
    index_of_id[graph->vertices[i].id] = static_cast<int>(i);
  }
  InitializePoses<Planar>(constant, index_of_id, semantics, graph, notes);
  InitializePoses<Spatial>(constant, index_of_id, semantics, graph, notes);
  InitializeLandmarks(constant, index_of_id, graph);
}

Eigen::Matrix3d NearestRotation(const Eigen::MatrixXd& a) {
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();
  if (a.rows() == 2) {
    rotation.topLeftCorner<2, 2>() =
        Eigen::Rotation2Dd(std::atan2(a(1, 0) - a(0, 1), a(0, 0) + a(1, 1)))
            .matrix();
    return rotation;
  }
  const Eigen::JacobiSVD<Eigen::Matrix3d> svd(
      Eigen::Matrix3d(a), Eigen::ComputeFullU | Eigen::ComputeFullV);
  Eigen::Matrix3d sign = Eigen::Matrix3d::Identity();
  sign(2, 2) =
      (svd.matrixU() * svd.matrixV().transpose()).determinant() < 0 ? -1.0 : 1.0;
  return svd.matrixU() * sign * svd.matrixV().transpose();
}

}  // namespace lieslam
