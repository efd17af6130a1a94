#include "lieslam/pgo/certification.h"

#include <ceres/ceres.h>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>
#include <Eigen/SVD>
#include <Eigen/SparseCholesky>
#include <Eigen/SparseCore>
#include <Spectra/MatOp/SparseSymMatProd.h>
#include <Spectra/SymEigsShiftSolver.h>
#include <Spectra/SymEigsSolver.h>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <map>
#include <memory>
#include <stdexcept>
#include <string>

#include "lieslam/factors/lifted_rotation_factor.h"
#include "lieslam/factors/lifted_translation_factor.h"
#include "lieslam/io/g2o_lie.h"
#include "lieslam/io/input_error.h"
#include "lieslam/lie/stiefel_manifold.h"
#include "lieslam/pgo/chordal_initialization.h"
#include "lieslam/solver/blas.h"
#include "lieslam/solver/multi_start.h"
#include "lieslam/solver/timing.h"
#include "src/pgo/disjoint_sets.h"
#include "src/pgo/metis_ordering.h"

namespace lieslam {
namespace {

using SparseMatrix = Eigen::SparseMatrix<double>;

// Column of t_i in X; Y_i follows in the next d columns.
int TranslationColumn(int pose, int dim) { return (dim + 1) * pose; }

// The sparse data matrix M with F(X) = tr(X M X^T) (header comment). Per
// edge: kappa A A^T with A (N x d) = I on Y_j's columns and -R_ij on Y_i's;
// tau a a^T with a = +1 at t_j, -1 at t_i, -t_ij on Y_i's columns.
SparseMatrix DataMatrix(const IsotropicGraph& graph) {
  const int d = graph.dim;
  const int n = static_cast<int>(graph.vertex_of_pose.size());
  std::vector<Eigen::Triplet<double>> entries;
  entries.reserve(graph.edges.size() * (4 * d * d + (d + 2) * (d + 2)));
  for (const IsotropicEdge& e : graph.edges) {
    const int yi = TranslationColumn(e.i, d) + 1, yj = TranslationColumn(e.j, d) + 1;
    const Eigen::Matrix3d& r = e.rotation;
    const Eigen::Matrix3d rrt = r * r.transpose();  // I unless raw
    for (int a = 0; a < d; ++a) {
      entries.emplace_back(yj + a, yj + a, e.kappa);
      for (int b = 0; b < d; ++b) {
        entries.emplace_back(yi + a, yi + b, e.kappa * rrt(a, b));
        entries.emplace_back(yi + a, yj + b, -e.kappa * r(a, b));
        entries.emplace_back(yj + b, yi + a, -e.kappa * r(a, b));
      }
    }
    // a's nonzeros: (column, value).
    std::pair<int, double> a[5];
    int size = 0;
    a[size++] = {TranslationColumn(e.j, d), 1.0};
    a[size++] = {TranslationColumn(e.i, d), -1.0};
    for (int c = 0; c < d; ++c) a[size++] = {yi + c, -e.translation(c)};
    for (int p = 0; p < size; ++p) {
      for (int q = 0; q < size; ++q) {
        entries.emplace_back(a[p].first, a[q].first,
                             e.tau * a[p].second * a[q].second);
      }
    }
  }
  const int columns = (d + 1) * n;
  SparseMatrix m(columns, columns);
  m.setFromTriplets(entries.begin(), entries.end());
  return m;
}

// The lifted poses: t (r per pose) and Y (r x d column-major per pose).
struct LiftedPoses {
  int rank = 0;
  int dim = 0;
  std::vector<double> t;
  std::vector<double> y;
  int num_poses() const { return static_cast<int>(t.size()) / rank; }
  double* translation(int i) { return t.data() + rank * i; }
  double* rotation(int i) { return y.data() + rank * dim * i; }
  // X, r x (d + 1) n.
  Eigen::MatrixXd Matrix() const {
    const int n = static_cast<int>(t.size()) / rank;
    Eigen::MatrixXd x(rank, (dim + 1) * n);
    for (int i = 0; i < n; ++i) {
      x.col(TranslationColumn(i, dim)) =
          Eigen::Map<const Eigen::VectorXd>(t.data() + rank * i, rank);
      x.middleCols(TranslationColumn(i, dim) + 1, dim) =
          Eigen::Map<const Eigen::MatrixXd>(y.data() + rank * dim * i, rank, dim);
    }
    return x;
  }
};

LiftedPoses Lift(const IsotropicPoses& poses, int dim, int rank) {
  LiftedPoses lifted;
  lifted.rank = rank;
  lifted.dim = dim;
  const int n = static_cast<int>(poses.rotations.size());
  lifted.t.assign(static_cast<size_t>(rank) * n, 0.0);
  lifted.y.assign(static_cast<size_t>(rank) * dim * n, 0.0);
  for (int i = 0; i < n; ++i) {
    Eigen::Map<Eigen::VectorXd>(lifted.translation(i), rank).head(dim) =
        poses.translations[i].head(dim);
    Eigen::Map<Eigen::MatrixXd>(lifted.rotation(i), rank, dim).topRows(dim) =
        poses.rotations[i].topLeftCorner(dim, dim);
  }
  return lifted;
}

double Objective(const SparseMatrix& m, const Eigen::MatrixXd& x) {
  return (x * m).cwiseProduct(x).sum();
}

ceres::Solver::Options SolverOptions(int threads, int max_iterations) {
  ceres::Solver::Options options;
  options.linear_solver_type = ceres::SPARSE_NORMAL_CHOLESKY;
  options.max_num_iterations = max_iterations;
  options.num_threads = threads;
  // The certificate's Lambda is exact only at a critical point: converge to
  // the rounding floor (cost changes of 1e-15 relative).
  options.function_tolerance = 1e-15;
  options.gradient_tolerance = 1e-14;
  options.parameter_tolerance = 1e-15;
  return options;
}

// Minimizes F over the lifted poses at their rank (t_1 held); adds its
// iterations and linear-solver time to *result.
void SolveAtRank(const IsotropicGraph& graph, int threads, LiftedPoses* x,
                 CertificationResult* result) {
  const int r = x->rank, d = x->dim;
  ceres::Problem::Options problem_options;
  problem_options.manifold_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
  ceres::Problem problem(problem_options);
  StiefelManifold stiefel(r, d);
  for (int i = 0; i < x->num_poses(); ++i) {
    problem.AddParameterBlock(x->translation(i), r);
    problem.AddParameterBlock(x->rotation(i), r * d, &stiefel);
  }
  problem.SetParameterBlockConstant(x->translation(0));
  for (const IsotropicEdge& e : graph.edges) {
    problem.AddResidualBlock(
        new LiftedRotationFactor(e.rotation, d, e.kappa, r), nullptr,
        x->rotation(e.i), x->rotation(e.j));
    problem.AddResidualBlock(
        new LiftedTranslationFactor(e.translation, d, e.tau, r), nullptr,
        x->translation(e.i), x->translation(e.j), x->rotation(e.i));
  }
  ceres::Solver::Options options = SolverOptions(threads, 1000);
  // The poses in METIS nested-dissection order, each t_i before its Y_i, as
  // the pose-graph solve orders its vertices (src/pgo/metis_ordering.h).
  std::vector<std::pair<int, int>> couplings;
  for (const IsotropicEdge& e : graph.edges) couplings.emplace_back(e.i, e.j);
  const std::vector<int> order = MetisOrdering(x->num_poses(), couplings);
  if (!order.empty()) {
    auto ordering = std::make_shared<ceres::ParameterBlockOrdering>();
    int group = 0;
    for (int pose : order) {
      ordering->AddElementToGroup(x->translation(pose), group++);
      ordering->AddElementToGroup(x->rotation(pose), group++);
    }
    options.linear_solver_ordering = ordering;
  }
  SetBlasThreads(threads);
  ceres::Solver::Summary summary;
  ceres::Solve(options, &problem, &summary);
  if (!summary.IsSolutionUsable()) {
    throw std::runtime_error(graph.path + ": certify: the rank-" +
                             std::to_string(r) + " solve failed: " +
                             summary.message);
  }
  result->ceres_iterations += static_cast<int>(summary.iterations.size()) - 1;
  result->linear_solver_seconds += summary.linear_solver_time_in_seconds;
}

// S = M - blockdiag(Lambda) at X; tr(Lambda) in *trace.
SparseMatrix CertificateMatrix(const SparseMatrix& m, const Eigen::MatrixXd& x,
                               int dim, double* trace) {
  const Eigen::MatrixXd xm = x * m;
  const int n = static_cast<int>(x.cols()) / (dim + 1);
  std::vector<Eigen::Triplet<double>> lambda;
  *trace = 0.0;
  for (int i = 0; i < n; ++i) {
    const int c = TranslationColumn(i, dim) + 1;
    const Eigen::MatrixXd product =
        x.middleCols(c, dim).transpose() * xm.middleCols(c, dim);
    const Eigen::MatrixXd block = 0.5 * (product + product.transpose());
    *trace += block.trace();
    for (int a = 0; a < dim; ++a) {
      for (int b = 0; b < dim; ++b) lambda.emplace_back(c + a, c + b, block(a, b));
    }
  }
  SparseMatrix blocks(m.rows(), m.cols());
  blocks.setFromTriplets(lambda.begin(), lambda.end());
  return m - blocks;
}

// y = (S + eta I)^{-1} x through the factor: Spectra's shift-and-invert
// operator for the fixed shift sigma = -eta the factor was made with.
class FactorSolve {
 public:
  using Scalar = double;
  explicit FactorSolve(const Eigen::SimplicialLLT<SparseMatrix>& factor,
                       Eigen::Index size)
      : factor_(factor), size_(size) {}
  Eigen::Index rows() const { return size_; }
  Eigen::Index cols() const { return size_; }
  void set_shift(double /*sigma*/) {}
  void perform_op(const double* x_in, double* y_out) const {
    Eigen::Map<Eigen::VectorXd>(y_out, size_) =
        factor_.solve(Eigen::Map<const Eigen::VectorXd>(x_in, size_));
  }

 private:
  const Eigen::SimplicialLLT<SparseMatrix>& factor_;
  Eigen::Index size_;
};

struct MinimumEigenpair {
  bool certified = false;  // S + eta I factorized: lambda_min >= -eta
  double value = 0.0;
  Eigen::VectorXd vector;
};

MinimumEigenpair MinimumEigen(const SparseMatrix& s, double eta) {
  const Eigen::Index size = s.rows();
  SparseMatrix shifted = s;
  for (Eigen::Index k = 0; k < size; ++k) shifted.coeffRef(k, k) += eta;
  const Eigen::SimplicialLLT<SparseMatrix> factor(shifted);
  MinimumEigenpair pair;
  const Eigen::Index ncv = std::min<Eigen::Index>(size, 20);
  if (factor.info() == Eigen::Success) {
    pair.certified = true;
    FactorSolve op(factor, size);
    Spectra::SymEigsShiftSolver<FactorSolve> eigen(op, 1, ncv, -eta);
    eigen.init();
    eigen.compute(Spectra::SortRule::LargestMagn, 1000, 1e-10);
    pair.value = eigen.info() == Spectra::CompInfo::Successful
                     ? eigen.eigenvalues()(0)
                     : -eta;
    return pair;
  }
  Spectra::SparseSymMatProd<double> op(s);
  Spectra::SymEigsSolver<Spectra::SparseSymMatProd<double>> eigen(
      op, 1, std::min<Eigen::Index>(size, 40));
  eigen.init();
  eigen.compute(Spectra::SortRule::SmallestAlge, 20000, 1e-10);
  if (eigen.info() != Spectra::CompInfo::Successful) {
    throw std::runtime_error(
        "certify: Lanczos did not converge to the minimum eigenvalue of S");
  }
  pair.value = eigen.eigenvalues()(0);
  pair.vector = eigen.eigenvectors().col(0);
  return pair;
}

// [X; alpha v^T] retracted blockwise onto St(d, r + 1), alpha halved from 1
// until F decreases (v is a direction of negative curvature of S).
LiftedPoses Escape(const SparseMatrix& m, const LiftedPoses& x,
                   const Eigen::VectorXd& v) {
  const int r = x.rank, d = x.dim, n = x.num_poses();
  const double f = Objective(m, x.Matrix());
  const StiefelManifold stiefel(r + 1, d);
  const Eigen::VectorXd zero = Eigen::VectorXd::Zero(stiefel.TangentSize());
  for (double alpha = 1.0; alpha > 1e-12; alpha /= 2) {
    LiftedPoses next;
    next.rank = r + 1;
    next.dim = d;
    next.t.resize(static_cast<size_t>(r + 1) * n);
    next.y.resize(static_cast<size_t>(r + 1) * d * n);
    for (int i = 0; i < n; ++i) {
      const int c = TranslationColumn(i, d);
      Eigen::Map<Eigen::VectorXd> t(next.translation(i), r + 1);
      t.head(r) = Eigen::Map<const Eigen::VectorXd>(x.t.data() + r * i, r);
      t(r) = alpha * v(c);
      Eigen::MatrixXd y(r + 1, d);
      y.topRows(r) = Eigen::Map<const Eigen::MatrixXd>(x.y.data() + r * d * i, r, d);
      y.row(r) = alpha * v.segment(c + 1, d).transpose();
      // Plus with a zero step is the polar retraction of y itself.
      stiefel.Plus(y.data(), zero.data(), next.rotation(i));
    }
    if (Objective(m, next.Matrix()) < f) return next;
  }
  throw std::runtime_error("certify: no descent along the negative-curvature "
                           "direction (lambda_min is at rounding level)");
}

// The rounded rotations and, with them fixed, the least-squares translations.
IsotropicPoses Round(const IsotropicGraph& graph, const LiftedPoses& x,
                     int threads) {
  const int r = x.rank, d = x.dim, n = x.num_poses();
  Eigen::MatrixXd gram = Eigen::MatrixXd::Zero(r, r);
  for (int i = 0; i < n; ++i) {
    const Eigen::Map<const Eigen::MatrixXd> y(x.y.data() + r * d * i, r, d);
    gram += y * y.transpose();
  }
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eigen(gram);
  // Eigenvalues ascending: the top d are the last columns, largest first.
  Eigen::MatrixXd top(r, d);
  for (int k = 0; k < d; ++k) top.col(k) = eigen.eigenvectors().col(r - 1 - k);
  std::vector<Eigen::MatrixXd> blocks(n);
  int positive = 0;
  for (int i = 0; i < n; ++i) {
    blocks[i] = top.transpose() *
                Eigen::Map<const Eigen::MatrixXd>(x.y.data() + r * d * i, r, d);
    if (blocks[i].determinant() > 0) ++positive;
  }
  IsotropicPoses poses;
  poses.rotations.assign(n, Eigen::Matrix3d::Identity());
  poses.translations.assign(n, Eigen::Vector3d::Zero());
  for (int i = 0; i < n; ++i) {
    if (2 * positive < n) blocks[i].row(d - 1) *= -1.0;
    const Eigen::JacobiSVD<Eigen::MatrixXd> svd(
        blocks[i], Eigen::ComputeFullU | Eigen::ComputeFullV);
    Eigen::MatrixXd sign = Eigen::MatrixXd::Identity(d, d);
    sign(d - 1, d - 1) =
        (svd.matrixU() * svd.matrixV().transpose()).determinant() > 0 ? 1 : -1;
    poses.rotations[i].topLeftCorner(d, d) =
        svd.matrixU() * sign * svd.matrixV().transpose();
  }
  // Translations: the linear least squares of the translation terms.
  LiftedPoses fixed = Lift(poses, d, d);
  ceres::Problem problem;
  for (int i = 0; i < n; ++i) {
    problem.AddParameterBlock(fixed.translation(i), d);
    problem.AddParameterBlock(fixed.rotation(i), d * d);
    problem.SetParameterBlockConstant(fixed.rotation(i));
  }
  problem.SetParameterBlockConstant(fixed.translation(0));
  for (const IsotropicEdge& e : graph.edges) {
    problem.AddResidualBlock(
        new LiftedTranslationFactor(e.translation, d, e.tau, d), nullptr,
        fixed.translation(e.i), fixed.translation(e.j), fixed.rotation(e.i));
  }
  ceres::Solver::Summary summary;
  ceres::Solve(SolverOptions(threads, 20), &problem, &summary);
  for (int i = 0; i < n; ++i) {
    poses.translations[i].head(d) =
        Eigen::Map<const Eigen::VectorXd>(fixed.translation(i), d);
  }
  return poses;
}

// Whether a symmetric information block is far from isotropic.
bool Anisotropic(const Eigen::MatrixXd& block) {
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eigen(block);
  const Eigen::VectorXd values = eigen.eigenvalues();
  return values.maxCoeff() > kAnisotropyLimit * values.minCoeff();
}

// tr(block^-1), or an InputError when the block is not positive definite.
double TraceOfInverse(const Eigen::MatrixXd& block, const std::string& path,
                      int line, const char* what) {
  const Eigen::LLT<Eigen::MatrixXd> llt(block);
  if (llt.info() != Eigen::Success) {
    throw InputError(path, line,
                     std::string("the information's ") + what +
                         " block is not positive definite");
  }
  return llt.solve(Eigen::MatrixXd::Identity(block.rows(), block.cols())).trace();
}

}  // namespace

double GapScale(const IsotropicGraph& graph, double f_sdp) {
  double total_weight = 0.0;
  for (const IsotropicEdge& e : graph.edges) total_weight += e.kappa + e.tau;
  return std::max(std::abs(f_sdp), 1e-10 * total_weight);
}

IsotropicWeights IsotropicWeightsOf(const G2oEdge& edge,
                                    const std::string& path) {
  const Eigen::MatrixXd& info = edge.information;
  IsotropicWeights weights;
  switch (edge.type) {
    case G2oEdgeType::kSE2:
      if (!(info(2, 2) > 0)) {
        throw InputError(path, edge.line,
                         "the information's rotation entry is not positive");
      }
      weights.kappa = info(2, 2);
      weights.tau = 2.0 / TraceOfInverse(info.topLeftCorner(2, 2), path,
                                         edge.line, "translation");
      return weights;
    case G2oEdgeType::kSE3Quat:
      weights.kappa = 3.0 / (2.0 * TraceOfInverse(info.bottomRightCorner(3, 3),
                                                  path, edge.line, "rotation"));
      weights.tau = 3.0 / TraceOfInverse(info.topLeftCorner(3, 3), path,
                                         edge.line, "translation");
      return weights;
    default:
      throw InputError(path, edge.line,
                       std::string(G2oTag(edge.type)) +
                           ": SE-Sync's isotropic weights are for pose-pose "
                           "edges only");
  }
}

Eigen::MatrixXd IsotropicInformation(G2oEdgeType type,
                                     const IsotropicWeights& weights,
                                     InformationSemantics semantics) {
  if (type == G2oEdgeType::kSE2) {
    return Eigen::Vector3d(weights.tau, weights.tau, 2 * weights.kappa)
        .asDiagonal();
  }
  // g2o's rotation error is the quaternion's vector part, phi / 2 to first
  // order, so its weight is 4 times that of phi.
  const double rotation =
      (semantics == InformationSemantics::kG2o ? 8 : 2) * weights.kappa;
  Eigen::Matrix<double, 6, 1> diagonal;
  diagonal << Eigen::Vector3d::Constant(weights.tau),
      Eigen::Vector3d::Constant(rotation);
  return diagonal.asDiagonal();
}

void UseIsotropicInformation(InformationSemantics semantics, G2oGraph* graph) {
  for (G2oEdge& edge : graph->edges) {
    edge.information = IsotropicInformation(
        edge.type, IsotropicWeightsOf(edge, graph->path), semantics);
  }
}

IsotropicGraph IsotropicGraphFromG2o(const G2oGraph& g2o,
                                     MeasuredRotation rotations) {
  IsotropicGraph graph;
  graph.path = g2o.path;
  graph.rotations = rotations;
  std::map<int, int> pose_of_id;
  int dim = 0;
  for (size_t v = 0; v < g2o.vertices.size(); ++v) {
    const G2oVertex& vertex = g2o.vertices[v];
    if (!IsPose(vertex.type)) {
      throw InputError(g2o.path, vertex.line,
                       std::string(G2oTag(vertex.type)) +
                           ": the certificate covers pose-pose edges only, "
                           "not landmarks");
    }
    const int vertex_dim = vertex.type == G2oVertexType::kSE2 ? 2 : 3;
    if (dim != 0 && vertex_dim != dim) {
      throw InputError(g2o.path, vertex.line,
                       "a " + std::to_string(vertex_dim) + "D pose in a " +
                           std::to_string(dim) + "D graph");
    }
    dim = vertex_dim;
    pose_of_id[vertex.id] = static_cast<int>(graph.vertex_of_pose.size());
    graph.vertex_of_pose.push_back(static_cast<int>(v));
  }
  if (g2o.edges.empty()) {
    throw std::invalid_argument(g2o.path + ": certify: the graph has no edges");
  }
  graph.dim = dim;
  const int n = static_cast<int>(graph.vertex_of_pose.size());
  DisjointSets components(n);
  for (const G2oEdge& edge : g2o.edges) {
    if (edge.type != G2oEdgeType::kSE2 && edge.type != G2oEdgeType::kSE3Quat) {
      throw InputError(g2o.path, edge.line,
                       std::string(G2oTag(edge.type)) +
                           ": the certificate covers pose-pose edges only");
    }
    IsotropicEdge e;
    e.i = pose_of_id.at(edge.vertices[0]);
    e.j = pose_of_id.at(edge.vertices[1]);
    const IsotropicWeights weights = IsotropicWeightsOf(edge, g2o.path);
    e.kappa = weights.kappa;
    e.tau = weights.tau;
    const Eigen::MatrixXd& info = edge.information;
    if (dim == 2) {
      const double angle = edge.measurement(2);
      e.rotation.topLeftCorner<2, 2>() = Eigen::Rotation2Dd(angle).matrix();
      e.translation.head<2>() = edge.measurement.head<2>();
      const Eigen::MatrixXd it = info.topLeftCorner(2, 2);
      const double coupling = info.block(0, 2, 2, 1).norm();
      if (Anisotropic(it) ||
          coupling * kAnisotropyLimit > std::min(it.norm(), info(2, 2))) {
        ++graph.anisotropic_edges;
      }
    } else {
      e.translation = edge.measurement.head<3>();
      const Eigen::Quaterniond q(edge.measurement(6), edge.measurement(3),
                                 edge.measurement(4), edge.measurement(5));
      e.rotation = q.normalized().toRotationMatrix();
      if (rotations == MeasuredRotation::kRawQuaternion) {
        const double s2 = edge.quaternion_norm * edge.quaternion_norm;
        e.rotation = s2 * e.rotation + (1.0 - s2) * Eigen::Matrix3d::Identity();
      }
      const Eigen::MatrixXd it = info.topLeftCorner(3, 3);
      const Eigen::MatrixXd ir = info.bottomRightCorner(3, 3);
      const double coupling = info.topRightCorner(3, 3).norm();
      if (Anisotropic(it) || Anisotropic(ir) ||
          coupling * kAnisotropyLimit > std::min(it.norm(), ir.norm())) {
        ++graph.anisotropic_edges;
      }
    }
    components.Join(e.i, e.j);
    graph.edges.push_back(e);
  }
  for (int i = 0; i < n; ++i) {
    if (components.Find(i) != 0) {
      const G2oVertex& vertex = g2o.vertices[graph.vertex_of_pose[i]];
      throw InputError(g2o.path, vertex.line,
                       "pose " + std::to_string(vertex.id) +
                           " is not connected to pose " +
                           std::to_string(g2o.vertices[graph.vertex_of_pose[0]].id) +
                           " by the edges: the certificate needs a connected "
                           "graph");
    }
  }
  graph.file_poses.rotations.assign(n, Eigen::Matrix3d::Identity());
  graph.file_poses.translations.assign(n, Eigen::Vector3d::Zero());
  if (g2o.has_vertex_lines) {
    for (int i = 0; i < n; ++i) {
      const Eigen::VectorXd& x = g2o.vertices[graph.vertex_of_pose[i]].estimate;
      if (dim == 2) {
        graph.file_poses.rotations[i].topLeftCorner<2, 2>() =
            Eigen::Rotation2Dd(x(2)).matrix();
        graph.file_poses.translations[i].head<2>() = x.head<2>();
      } else {
        graph.file_poses.rotations[i] =
            Eigen::Quaterniond(x(6), x(3), x(4), x(5)).normalized().toRotationMatrix();
        graph.file_poses.translations[i] = x.head<3>();
      }
    }
  }
  return graph;
}

double IsotropicObjective(const IsotropicGraph& graph,
                          const IsotropicPoses& poses) {
  const int d = graph.dim;
  double f = 0.0;
  for (const IsotropicEdge& e : graph.edges) {
    const Eigen::MatrixXd ri = poses.rotations[e.i].topLeftCorner(d, d);
    const Eigen::MatrixXd rj = poses.rotations[e.j].topLeftCorner(d, d);
    const Eigen::MatrixXd rij = e.rotation.topLeftCorner(d, d);
    f += e.kappa * (rj - ri * rij).squaredNorm();
    f += e.tau * (poses.translations[e.j].head(d) - poses.translations[e.i].head(d) -
                  ri * e.translation.head(d))
                     .squaredNorm();
  }
  return f;
}

double SeSyncPrintedObjective(const IsotropicGraph& graph,
                              const IsotropicPoses& poses) {
  const int d = graph.dim;
  double offset = 0.0;
  for (const IsotropicEdge& e : graph.edges) {
    offset += e.kappa * (e.rotation.topLeftCorner(d, d).squaredNorm() - d);
  }
  return IsotropicObjective(graph, poses) - offset;
}

CertificationResult Certify(const IsotropicGraph& graph,
                            const IsotropicPoses& start,
                            const CertifyOptions& options) {
  const int d = graph.dim;
  if (options.initial_rank < d || options.max_rank < options.initial_rank ||
      options.max_rank > kMaxStiefelRank || !(options.eta > 0)) {
    throw std::invalid_argument(
        "certify: need d <= initial rank <= max rank <= " +
        std::to_string(kMaxStiefelRank) + " and eta > 0");
  }
  const SparseMatrix m = DataMatrix(graph);
  CertificationResult result;
  LiftedPoses x = Lift(start, d, options.initial_rank);
  const auto begin = std::chrono::steady_clock::now();
  while (true) {
    auto stage = std::chrono::steady_clock::now();
    SolveAtRank(graph, options.threads, &x, &result);
    result.staircase_seconds += SecondsSince(stage);
    stage = std::chrono::steady_clock::now();
    const Eigen::MatrixXd matrix = x.Matrix();
    double trace = 0.0;
    const SparseMatrix s = CertificateMatrix(m, matrix, d, &trace);
    const MinimumEigenpair eigen = MinimumEigen(s, options.eta);
    result.eigenvalue_seconds += SecondsSince(stage);
    result.rank = x.rank;
    result.lambda_min = eigen.value;
    result.lambda_min_per_rank.push_back(eigen.value);
    result.lifted = matrix;
    result.f_sdp = trace;
    result.f_relaxed = Objective(m, matrix);
    if (eigen.certified) {
      result.certified = true;
      break;
    }
    if (x.rank >= options.max_rank || SecondsSince(begin) > options.max_seconds) {
      result.hit_limit = true;
      break;
    }
    stage = std::chrono::steady_clock::now();
    x = Escape(m, x, eigen.vector);
    result.staircase_seconds += SecondsSince(stage);
    ++result.rank_increases;
  }
  const auto stage = std::chrono::steady_clock::now();
  result.rounded = Round(graph, x, options.threads);
  result.f_rounded = IsotropicObjective(graph, result.rounded);
  result.relative_gap =
      (result.f_rounded - result.f_sdp) / GapScale(graph, result.f_sdp);
  result.rounding_seconds = SecondsSince(stage);
  return result;
}

IsotropicPoses ChordalStart(const IsotropicGraph& graph, G2oGraph g2o) {
  std::vector<bool> constant(g2o.vertices.size(), false);
  constant[graph.vertex_of_pose[0]] = true;
  if (!g2o.has_vertex_lines) {
    for (G2oVertex& vertex : g2o.vertices) {
      vertex.estimate = graph.dim == 2 ? Eigen::VectorXd::Zero(3)
                                       : (Eigen::VectorXd(7) << 0, 0, 0, 0, 0, 0, 1)
                                             .finished();
    }
  }
  std::vector<std::string> notes;
  InitializeChordal(constant, InformationSemantics::kG2o, &g2o, &notes);
  g2o.has_vertex_lines = true;
  return IsotropicGraphFromG2o(g2o).file_poses;
}

void StorePoses(const IsotropicGraph& isotropic, const IsotropicPoses& poses,
                G2oGraph* graph) {
  for (size_t i = 0; i < isotropic.vertex_of_pose.size(); ++i) {
    Eigen::VectorXd& x = graph->vertices[isotropic.vertex_of_pose[i]].estimate;
    if (isotropic.dim == 2) {
      const Eigen::Matrix2d r = poses.rotations[i].topLeftCorner<2, 2>();
      x.resize(3);
      x << poses.translations[i].head<2>(), std::atan2(r(1, 0), r(0, 0));
    } else {
      const Eigen::Quaterniond q(poses.rotations[i]);
      x.resize(7);
      x << poses.translations[i], q.x(), q.y(), q.z(), q.w();
    }
  }
  graph->has_vertex_lines = true;
}

VertexCertificate CertifyVertices(const IsotropicGraph& graph,
                                  const G2oGraph& g2o,
                                  const CertifyOptions& options) {
  VertexCertificate result;
  const auto start = std::chrono::steady_clock::now();
  const IsotropicPoses chordal = ChordalStart(graph, g2o);
  result.chordal_seconds = SecondsSince(start);
  result.staircase = Certify(graph, chordal, options);
  result.f_vertices = IsotropicObjective(graph, graph.file_poses);
  result.vertices_gap = (result.f_vertices - result.staircase.f_sdp) /
                        GapScale(graph, result.staircase.f_sdp);
  result.vertices_optimal =
      result.staircase.certified && result.vertices_gap <= kOptimalRelativeGap;
  return result;
}

CertifiedPoseGraph OptimizeG2oCertified(const G2oGraph& graph,
                                        const PoseGraphOptions& options,
                                        const CertifyOptions& certify,
                                        G2oGraph* optimized) {
  const IsotropicGraph isotropic = IsotropicGraphFromG2o(graph, certify.rotations);
  CertifiedPoseGraph result;
  result.certificate = CertifyVertices(isotropic, graph, certify);
  G2oGraph rounded = graph;
  StorePoses(isotropic, result.certificate.staircase.rounded, &rounded);
  PoseGraphOptions refine = options;
  refine.initialization = InitStrategy::kFile;
  const auto start = std::chrono::steady_clock::now();
  result.refined = OptimizeG2o(rounded, refine, optimized);
  result.refinement_seconds = SecondsSince(start);
  G2oGraph usual;
  result.from_pgo_start = OptimizeG2o(graph, options, &usual);
  // Relative 1e-6 as the starts compare; or, for graphs solved to zero
  // residual, both costs below 1e-9 (chi2 units: far below one residual's
  // noise).
  const double usual_cost = result.from_pgo_start.solve.final_cost;
  const double refined_cost = result.refined.solve.final_cost;
  result.same_optimum = ReachesOptimum(usual_cost, refined_cost) ||
                        std::abs(usual_cost - refined_cost) <= 1e-9;
  return result;
}

double MinimumEigenvalue(const IsotropicGraph& graph, const Eigen::MatrixXd& x,
                         double eta, bool* certified) {
  double trace = 0.0;
  const MinimumEigenpair eigen = MinimumEigen(
      CertificateMatrix(DataMatrix(graph), x, graph.dim, &trace), eta);
  *certified = eigen.certified;
  return eigen.value;
}

Eigen::MatrixXd DenseCertificateMatrix(const IsotropicGraph& graph,
                                       const Eigen::MatrixXd& x,
                                       double* trace_lambda) {
  return Eigen::MatrixXd(
      CertificateMatrix(DataMatrix(graph), x, graph.dim, trace_lambda));
}

}  // namespace lieslam
