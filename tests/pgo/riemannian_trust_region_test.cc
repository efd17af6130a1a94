// The translation-eliminated relaxation and its trust region
// (src/pgo/riemannian_trust_region.h): the Riemannian gradient against
// central differences of f along the retraction, the Hessian-vector product
// against central differences of the Riemannian gradient, the symmetry of
// the Hessian and the preconditioner, the optimal translations, and the
// trust region against Levenberg-Marquardt on the same staircase. States:
// random points of St(d, r)^n (non-zero residuals), the noise-free solution
// (zero residual) and rotations near pi, for d = 2 and 3.
#include "src/pgo/riemannian_trust_region.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <Eigen/QR>
#include <cmath>
#include <ostream>
#include <random>
#include <vector>

namespace lieslam {
namespace {

using Matrix = Eigen::MatrixXd;

constexpr int kRank = 5;

Eigen::Matrix3d Rotation(int dim, const Eigen::Vector3d& w) {
  if (dim == 2) {
    Eigen::Matrix3d r = Eigen::Matrix3d::Identity();
    r.topLeftCorner<2, 2>() = Eigen::Rotation2Dd(w(2)).matrix();
    return r;
  }
  return Eigen::AngleAxisd(w.norm(), w.normalized()).toRotationMatrix();
}

// A chain of `n` poses with loop closures to the pose 3 back, measurements
// perturbed by `noise` (rad, m). Poses turn by `turn` rad per step about a
// fixed axis, so turn near pi puts every relative rotation near pi.
IsotropicGraph Graph(int dim, int n, double turn, double noise, unsigned seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> gauss(0.0, noise);
  IsotropicGraph graph;
  graph.dim = dim;
  graph.path = "graph";
  const Eigen::Vector3d axis = dim == 2 ? Eigen::Vector3d::UnitZ()
                                        : Eigen::Vector3d(0.3, -0.5, 1).normalized();
  for (int i = 0; i < n; ++i) {
    graph.vertex_of_pose.push_back(i);
    graph.file_poses.rotations.push_back(Rotation(dim, turn * i * axis));
    Eigen::Vector3d t(std::cos(0.4 * i), std::sin(0.4 * i), dim == 2 ? 0.0 : 0.2 * i);
    graph.file_poses.translations.push_back(3.0 * t);
  }
  auto add = [&](int i, int j) {
    IsotropicEdge e;
    e.i = i;
    e.j = j;
    const Eigen::Matrix3d& ri = graph.file_poses.rotations[i];
    e.rotation = ri.transpose() * graph.file_poses.rotations[j] *
                 Rotation(dim, Eigen::Vector3d(gauss(rng), gauss(rng), gauss(rng)));
    e.translation = ri.transpose() * (graph.file_poses.translations[j] -
                                      graph.file_poses.translations[i]);
    for (int a = 0; a < dim; ++a) e.translation(a) += gauss(rng);
    e.kappa = 1.5 + i % 3;
    e.tau = 4.0 + j % 2;
    graph.edges.push_back(e);
  };
  for (int i = 0; i + 1 < n; ++i) add(i, i + 1);
  for (int i = 0; i + 3 < n; i += 2) add(i, i + 3);
  return graph;
}

// The graph's poses lifted to rank r: each block [R_i^T 0].
Matrix LiftedRotations(const IsotropicGraph& graph, int rank) {
  const int d = graph.dim;
  const int n = static_cast<int>(graph.vertex_of_pose.size());
  Matrix v = Matrix::Zero(d * n, rank);
  for (int i = 0; i < n; ++i) {
    v.block(d * i, 0, d, d) = graph.file_poses.rotations[i].topLeftCorner(d, d).transpose();
  }
  return v;
}

// Random blocks with orthonormal rows (Q of a Gaussian matrix's QR).
Matrix RandomRotations(int dim, int n, int rank, std::mt19937* rng) {
  std::normal_distribution<double> gauss(0.0, 1.0);
  Matrix v(dim * n, rank);
  for (int i = 0; i < n; ++i) {
    Matrix a(rank, dim);
    for (int k = 0; k < a.size(); ++k) a.data()[k] = gauss(*rng);
    const Eigen::HouseholderQR<Matrix> qr(a);
    v.middleRows(dim * i, dim) =
        (qr.householderQ() * Matrix::Identity(rank, dim)).transpose();
  }
  return v;
}

Matrix RandomTangent(const LiftedProblem& problem, const Matrix& v, std::mt19937* rng) {
  std::normal_distribution<double> gauss(0.0, 1.0);
  Matrix z(v.rows(), v.cols());
  for (int k = 0; k < z.size(); ++k) z.data()[k] = gauss(*rng);
  problem.Project(v, &z);
  return z / z.norm();
}

double Inner(const Matrix& a, const Matrix& b) { return a.cwiseProduct(b).sum(); }

Matrix RiemannianGradient(const LiftedProblem& problem, const Matrix& v) {
  Matrix euclidean;
  problem.Evaluate(v, &euclidean);
  return problem.Gradient(v, euclidean);
}

struct State {
  const char* name;
  int dim;
  double turn;
  double noise;
  bool random_point;
};

void PrintTo(const State& state, std::ostream* out) { *out << state.name; }

class RiemannianDerivatives : public ::testing::TestWithParam<State> {};

TEST_P(RiemannianDerivatives, MatchCentralDifferencesAlongTheRetraction) {
  const State state = GetParam();
  const IsotropicGraph graph = Graph(state.dim, 9, state.turn, state.noise, 7);
  const LiftedProblem problem(graph, DataMatrix(graph));
  std::mt19937 rng(11);
  const Matrix v = state.random_point
                       ? RandomRotations(state.dim, 9, kRank, &rng)
                       : LiftedRotations(graph, kRank);
  Matrix euclidean;
  const double f = problem.Evaluate(v, &euclidean);
  const Matrix gradient = problem.Gradient(v, euclidean);
  const Matrix multipliers = problem.Multipliers(v, euclidean);
  // Scale of f's derivatives: weights (up to 5) times squared lengths (up
  // to ~10 m^2) times edges (~12), about 1e3; h = 1e-5 leaves truncation
  // h^2 f''' ~ 1e-7 and rounding eps f / h ~ 1e-8 on values of order 1e3:
  // 1e-6 relative to that scale bounds both with margin.
  const double h = 1e-5;
  const double scale = std::max(1.0, std::abs(f));
  for (int trial = 0; trial < 3; ++trial) {
    const Matrix z = RandomTangent(problem, v, &rng);
    Matrix unused;
    const double forward = problem.Evaluate(problem.Retract(v, h * z), &unused);
    const double backward = problem.Evaluate(problem.Retract(v, -h * z), &unused);
    EXPECT_NEAR((forward - backward) / (2 * h), Inner(gradient, z), 1e-6 * scale)
        << state.name;
    // Hess f[z] = Proj_V(d/dt grad f(R_V(t z))) at t = 0, for any retraction.
    Matrix difference = (RiemannianGradient(problem, problem.Retract(v, h * z)) -
                         RiemannianGradient(problem, problem.Retract(v, -h * z))) /
                        (2 * h);
    problem.Project(v, &difference);
    const Matrix hessian_z = problem.HessianProduct(v, multipliers, z);
    EXPECT_LT((difference - hessian_z).norm(), 1e-6 * std::max(1.0, hessian_z.norm()))
        << state.name << ": |Hz| " << hessian_z.norm();
  }
  // Both operators are symmetric on the tangent space; the preconditioner
  // is positive definite there. Relative 1e-12: products of order-one
  // tangent vectors with operators of norm ~1e3, rounding only.
  const Matrix a = RandomTangent(problem, v, &rng), b = RandomTangent(problem, v, &rng);
  const Matrix ha = problem.HessianProduct(v, multipliers, a);
  const Matrix hb = problem.HessianProduct(v, multipliers, b);
  EXPECT_NEAR(Inner(ha, b), Inner(a, hb), 1e-12 * ha.norm() * hb.norm() + 1e-12);
  const Matrix pa = problem.Precondition(v, a), pb = problem.Precondition(v, b);
  EXPECT_NEAR(Inner(pa, b), Inner(a, pb), 1e-10 * pa.norm() * pb.norm());
  EXPECT_GT(Inner(pa, a), 0.0);
}

INSTANTIATE_TEST_SUITE_P(
    States, RiemannianDerivatives,
    ::testing::Values(State{"2D random", 2, 0.3, 0.1, true},
                      State{"2D solution", 2, 0.3, 0.0, false},
                      State{"2D near pi", 2, M_PI - 1e-3, 0.05, false},
                      State{"3D random", 3, 0.3, 0.1, true},
                      State{"3D solution", 3, 0.3, 0.0, false},
                      State{"3D near pi", 3, M_PI - 1e-3, 0.05, false}),
    [](const ::testing::TestParamInfo<State>& info) {
      std::string name = info.param.name;
      for (char& c : name) {
        if (c == ' ') c = '_';
      }
      return name;
    });

TEST(RiemannianTrustRegion, TranslationsAreOptimalAndLiftingRoundTrips) {
  const IsotropicGraph graph = Graph(3, 9, 0.3, 0.1, 5);
  const LiftedProblem problem(graph, DataMatrix(graph));
  std::mt19937 rng(2);
  const Matrix v = RandomRotations(3, 9, kRank, &rng);
  const Matrix x = problem.LiftedOf(v);
  EXPECT_EQ((problem.RotationsOf(x) - v).norm(), 0.0);
  // F over the translations is convex with minimum at T(V): moving any
  // pose's translation raises F, by tau-weighted squares of the step.
  Matrix t = problem.OptimalTranslations(v), unused;
  const double f = problem.EvaluateResiduals(t, v, &unused);
  EXPECT_EQ(f, problem.Evaluate(v, &unused));
  for (int i = 1; i < 9; ++i) {
    Matrix moved = t;
    moved.row(i).array() += 1e-4;
    EXPECT_GT(problem.EvaluateResiduals(moved, v, &unused), f);
  }
}

TEST(RiemannianTrustRegion, ConvergesFromARandomPointToTheGradientTolerance) {
  for (int dim : {2, 3}) {
    const IsotropicGraph graph = Graph(dim, 12, 0.3, 0.1, 4);
    const LiftedProblem problem(graph, DataMatrix(graph));
    std::mt19937 rng(8);
    Matrix v = RandomRotations(dim, 12, kRank, &rng);
    const double start = problem.Gradient(v, [&] {
      Matrix g;
      problem.Evaluate(v, &g);
      return g;
    }()).norm();
    TrustRegionOptions options;
    const TrustRegionSummary summary = MinimizeTrustRegion(problem, options, &v);
    EXPECT_TRUE(summary.converged) << dim << "D";
    EXPECT_LE(summary.gradient_norm, options.gradient_tolerance * start) << dim << "D";
    EXPECT_NEAR(summary.gradient_norm, RiemannianGradient(problem, v).norm(), 1e-12);
    // Every block stays on the Stiefel manifold (polar retraction: to
    // rounding).
    for (int i = 0; i < 12; ++i) {
      const Matrix block = v.middleRows(dim * i, dim);
      EXPECT_LT((block * block.transpose() - Matrix::Identity(dim, dim)).norm(), 1e-13);
    }
  }
}

TEST(RiemannianTrustRegion, ReachesLevenbergMarquardtsOptimumInFewerSteps) {
  for (int dim : {2, 3}) {
    const IsotropicGraph graph = Graph(dim, 30, 0.3, 0.1, 9);
    CertifyOptions options;
    const CertificationResult trust = Certify(graph, graph.file_poses, options);
    options.solver = StaircaseSolver::kLevenbergMarquardt;
    const CertificationResult lm = Certify(graph, graph.file_poses, options);
    ASSERT_TRUE(trust.certified);
    ASSERT_TRUE(lm.certified);
    // Both converge to the rounding floor of a graph with F ~ 10: the
    // optimum to 1e-10 relative, far tighter than any comparison needs.
    EXPECT_NEAR(trust.f_sdp, lm.f_sdp, 1e-10 * lm.f_sdp) << dim << "D";
    EXPECT_NEAR(trust.f_rounded, lm.f_rounded, 1e-10 * lm.f_rounded) << dim << "D";
    EXPECT_EQ(trust.factorizations, 1);
    EXPECT_GT(trust.cg_iterations, 0);
    EXPECT_LE(trust.iterations, lm.iterations) << dim << "D";
  }
}

}  // namespace
}  // namespace lieslam
