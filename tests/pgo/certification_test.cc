// SE-Sync's certificate (lieslam/pgo/certification.h): the isotropic weights
// and objective, lambda_min against a dense eigensolver, the staircase's
// escape from a rank-d local minimum, rounding, refusals of graphs it does not
// cover, and on the benchmark graphs (skip without the data) certification at
// rank 5 with SE-Sync's optimal values.
#include "lieslam/pgo/certification.h"

#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "lieslam/io/input_error.h"
#include "testing/data_folder.h"

namespace lieslam {
namespace {

Eigen::Matrix3d Planar(double angle) {
  Eigen::Matrix3d r = Eigen::Matrix3d::Identity();
  r.topLeftCorner<2, 2>() = Eigen::Rotation2Dd(angle).matrix();
  return r;
}

// A 2D ring of n poses on a circle of radius 5 with exact odometry, kappa 1
// and tau `tau`: the global minimum is F = 0.
IsotropicGraph Ring(int n, double tau) {
  IsotropicGraph graph;
  graph.dim = 2;
  graph.path = "ring";
  std::vector<Eigen::Vector3d> p(n);
  for (int i = 0; i < n; ++i) {
    const double a = 2 * M_PI * i / n;
    p[i] = Eigen::Vector3d(5 * std::cos(a), 5 * std::sin(a), 0);
    graph.vertex_of_pose.push_back(i);
  }
  for (int i = 0; i < n; ++i) {
    const int j = (i + 1) % n;
    IsotropicEdge e;
    e.i = i;
    e.j = j;
    e.rotation = Planar(2 * M_PI / n);
    e.translation = Planar(2 * M_PI * i / n).transpose() * (p[j] - p[i]);
    e.kappa = 1.0;
    e.tau = tau;
    graph.edges.push_back(e);
  }
  graph.file_poses.rotations.resize(n);
  graph.file_poses.translations = p;
  for (int i = 0; i < n; ++i) graph.file_poses.rotations[i] = Planar(2 * M_PI * i / n);
  return graph;
}

// The ring's poses with `extra` additional turns of the rotations around it:
// a twisted state, a local minimum of rotation synchronization over SO(2)
// when cos(2 pi extra / n) > 0.
IsotropicPoses Twisted(const IsotropicGraph& ring, int extra) {
  IsotropicPoses poses = ring.file_poses;
  const int n = static_cast<int>(poses.rotations.size());
  for (int i = 0; i < n; ++i) {
    poses.rotations[i] = Planar(2 * M_PI * (1 + extra) * i / n);
  }
  return poses;
}

double DenseMinimumEigenvalue(const IsotropicGraph& graph,
                              const Eigen::MatrixXd& x) {
  double trace = 0.0;
  const Eigen::MatrixXd s = DenseCertificateMatrix(graph, x, &trace);
  return Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(s).eigenvalues()(0);
}

TEST(Certification, ExactRingCertifiesAtZeroCost) {
  const IsotropicGraph ring = Ring(12, 0.5);
  EXPECT_NEAR(IsotropicObjective(ring, ring.file_poses), 0.0, 1e-20);
  const CertificationResult result = Certify(ring, ring.file_poses, {});
  EXPECT_TRUE(result.certified);
  EXPECT_EQ(result.rank, 5);
  EXPECT_EQ(result.rank_increases, 0);
  // A zero-residual optimum: F and the bound are zero up to rounding of
  // order-one numbers squared.
  EXPECT_LT(result.f_rounded, 1e-18);
  EXPECT_LT(std::abs(result.f_sdp), 1e-12);
}

TEST(Certification, StaircaseEscapesARankDLocalMinimumAndCertifies) {
  // Two extra turns on a 12-ring: stable over SO(2) (cos 60 deg > 0), so the
  // rank-2 solve from there stops at F > 0 with lambda_min(S) < 0; at rank 3
  // the twist unwinds through the new dimension to the global minimum F = 0.
  const IsotropicGraph ring = Ring(12, 0.01);
  CertifyOptions options;
  options.initial_rank = 2;
  const CertificationResult result = Certify(ring, Twisted(ring, 2), options);
  ASSERT_GE(result.lambda_min_per_rank.size(), 2u);
  EXPECT_LT(result.lambda_min_per_rank[0], -options.eta);
  EXPECT_TRUE(result.certified);
  EXPECT_GE(result.rank_increases, 1);
  EXPECT_LT(result.f_rounded, 1e-12);
  // With its rank limit at 2 the staircase stops uncertified.
  options.max_rank = 2;
  const CertificationResult limited = Certify(ring, Twisted(ring, 2), options);
  EXPECT_FALSE(limited.certified);
  EXPECT_TRUE(limited.hit_limit);
  EXPECT_GT(limited.f_rounded, 1.0);  // the twist's cost, 12 (2 - 2 cos 60)
}

TEST(Certification, LambdaMinMatchesADenseEigensolver) {
  // A noisy 3D graph: a 4 x 3 grid of poses with odometry and loop closures,
  // measurements perturbed by 0.1 rad and 0.1 m.
  std::mt19937 rng(3);
  std::normal_distribution<double> noise(0.0, 0.1);
  IsotropicGraph graph;
  graph.dim = 3;
  graph.path = "grid";
  const int n = 12;
  std::vector<Eigen::Matrix3d> r(n);
  std::vector<Eigen::Vector3d> t(n);
  for (int i = 0; i < n; ++i) {
    r[i] = Eigen::AngleAxisd(0.3 * i, Eigen::Vector3d(0.2, 0.5, 1).normalized())
               .toRotationMatrix();
    t[i] = Eigen::Vector3d(i % 4, i / 4, 0.1 * i);
    graph.vertex_of_pose.push_back(i);
  }
  auto add = [&](int i, int j) {
    IsotropicEdge e;
    e.i = i;
    e.j = j;
    const Eigen::Vector3d w(noise(rng), noise(rng), noise(rng));
    e.rotation = r[i].transpose() * r[j] *
                 Eigen::AngleAxisd(w.norm(), w.normalized()).toRotationMatrix();
    e.translation = r[i].transpose() * (t[j] - t[i]) +
                    Eigen::Vector3d(noise(rng), noise(rng), noise(rng));
    e.kappa = 2.0;
    e.tau = 5.0;
    graph.edges.push_back(e);
  };
  for (int i = 0; i + 1 < n; ++i) add(i, i + 1);
  for (int i = 0; i + 4 < n; ++i) add(i, i + 4);
  graph.file_poses.rotations = r;
  graph.file_poses.translations = t;
  const CertificationResult result = Certify(graph, graph.file_poses, {});
  ASSERT_TRUE(result.certified);
  // At the certified solution: S has the solution's r rows and the
  // translation gauge in its null space, so lambda_min is at rounding level
  // (|S| ~ 10: 1e-9 leaves margin for the Lanczos tolerance of 1e-10).
  bool certified = false;
  EXPECT_NEAR(MinimumEigenvalue(graph, result.lifted, 1e-5, &certified),
              DenseMinimumEigenvalue(graph, result.lifted), 1e-9);
  EXPECT_TRUE(certified);
  EXPECT_NEAR(result.lambda_min, DenseMinimumEigenvalue(graph, result.lifted),
              1e-9);
  // At a point that is not critical, S is indefinite: the plain Lanczos
  // path, against the dense value (relative 1e-8: Lanczos converges to 1e-10
  // of the eigenvalue's scale).
  Eigen::MatrixXd x = result.lifted;
  for (int k = 0; k < x.size(); ++k) x.data()[k] += noise(rng);
  const double dense = DenseMinimumEigenvalue(graph, x);
  ASSERT_LT(dense, -1e-3);
  EXPECT_NEAR(MinimumEigenvalue(graph, x, 1e-5, &certified), dense,
              1e-8 * std::abs(dense));
  EXPECT_FALSE(certified);
  // The bound is below the rounded cost, which is the best of the file's
  // vertices and the rounded poses (relative gap at rounding level).
  EXPECT_LE(result.f_sdp, result.f_rounded * (1 + 1e-9));
  EXPECT_LE(result.f_rounded, IsotropicObjective(graph, graph.file_poses));
  EXPECT_LT(result.relative_gap, 1e-9);
}

G2oGraph ReadText(const std::string& text) {
  std::istringstream in(text);
  std::vector<std::string> warnings;
  return ReadG2o(in, "graph.g2o", G2oReadOptions(), &warnings);
}

void ExpectInputError(const std::string& text, const std::string& message) {
  try {
    IsotropicGraphFromG2o(ReadText(text));
    ADD_FAILURE() << "no error for " << text;
  } catch (const InputError& error) {
    EXPECT_NE(std::string(error.what()).find(message), std::string::npos)
        << error.what();
  }
}

TEST(Certification, RefusesGraphsOutsideTheRelaxation) {
  const std::string info2 = " 10 0 0 10 0 100";
  ExpectInputError("VERTEX_SE2 0 0 0 0\nVERTEX_SE2 1 1 0 0\nVERTEX_SE2 2 2 0 0\n"
                   "EDGE_SE2 0 1 1 0 0" + info2 + "\n",
                   "graph.g2o:3: pose 2 is not connected to pose 0");
  ExpectInputError("VERTEX_SE2 0 0 0 0\nVERTEX_XY 1 1 0\n"
                   "EDGE_SE2_XY 0 1 1 0 1 0 1\n",
                   "graph.g2o:2: VERTEX_XY: the certificate covers pose-pose");
  ExpectInputError("VERTEX_SE2 0 0 0 0\nVERTEX_SE3:QUAT 1 0 0 0 0 0 0 1\n",
                   "graph.g2o:2: a 3D pose in a 2D graph");
  ExpectInputError("VERTEX_SE2 0 0 0 0\nVERTEX_SE2 1 1 0 0\n"
                   "EDGE_SE2 0 1 1 0 0 10 0 0 10 0 0\n",
                   "graph.g2o:3: information matrix is not symmetric positive "
                   "definite");
}

TEST(Certification, IsotropicWeightsAreSeSyncs) {
  // 2D: kappa = I_33, tau = 2 / tr(I_t^-1); 3D: kappa = 3 / (2 tr(I_R^-1)),
  // tau = 3 / tr(I_t^-1), over g2o's blocks.
  const IsotropicGraph planar = IsotropicGraphFromG2o(ReadText(
      "VERTEX_SE2 0 0 0 0\nVERTEX_SE2 1 1 0 0\n"
      "EDGE_SE2 0 1 1 0 0.1 4 0 0 1 0 50\n"));
  EXPECT_DOUBLE_EQ(planar.edges[0].kappa, 50.0);
  EXPECT_DOUBLE_EQ(planar.edges[0].tau, 2.0 / (0.25 + 1.0));
  EXPECT_EQ(planar.anisotropic_edges, 0);  // condition number 4
  const IsotropicGraph spatial = IsotropicGraphFromG2o(ReadText(
      "VERTEX_SE3:QUAT 0 0 0 0 0 0 0 1\nVERTEX_SE3:QUAT 1 1 0 0 0 0 0 1\n"
      "EDGE_SE3:QUAT 0 1 1 0 0 0 0 0 1 "
      "1 0 0 0 0 0 2 0 0 0 0 4 0 0 0 100 0 0 200 0 400\n"));
  EXPECT_DOUBLE_EQ(spatial.edges[0].tau, 3.0 / (1 + 0.5 + 0.25));
  EXPECT_DOUBLE_EQ(spatial.edges[0].kappa, 3.0 / (2 * (0.01 + 0.005 + 0.0025)));
}

TEST(Certification, IsotropicInformationIsSeSyncsWeightsAsG2oMatrices) {
  const IsotropicWeights w{2.0, 3.0};
  Eigen::MatrixXd planar = Eigen::Vector3d(3, 3, 4).asDiagonal();
  EXPECT_EQ(
      IsotropicInformation(G2oEdgeType::kSE2, w, InformationSemantics::kG2o),
      planar);
  Eigen::VectorXd g2o(6), lie(6);
  g2o << 3, 3, 3, 16, 16, 16;
  lie << 3, 3, 3, 4, 4, 4;
  EXPECT_EQ(IsotropicInformation(G2oEdgeType::kSE3Quat, w,
                                 InformationSemantics::kG2o),
            Eigen::MatrixXd(g2o.asDiagonal()));
  EXPECT_EQ(IsotropicInformation(G2oEdgeType::kSE3Quat, w,
                                 InformationSemantics::kLie),
            Eigen::MatrixXd(lie.asDiagonal()));
  // Only pose-pose edges have SE-Sync weights.
  G2oGraph landmarks = ReadText(
      "VERTEX_SE2 0 0 0 0\nVERTEX_XY 1 1 0\n"
      "EDGE_SE2_XY 0 1 1 0 1 0 1\n");
  try {
    UseIsotropicInformation(InformationSemantics::kG2o, &landmarks);
    ADD_FAILURE() << "no error";
  } catch (const InputError& error) {
    EXPECT_STREQ(error.what(),
                 "graph.g2o:3: EDGE_SE2_XY: SE-Sync's isotropic "
                 "weights are for pose-pose edges only");
  }
}

// A noisy pose graph as g2o text: 20 poses on a helix (2D: a spiral) of 8
// per turn, odometry and a loop closure from each pose to the one a turn
// on, each measurement perturbed by a rotation and a translation of 0.05
// (rad, m) per axis; the information is diag(50 I, 200 I) but for the first
// edge's, whose blocks 100 I are coupled by 150 I (eigenvalue -50).
std::string NoisyHelix(int dim) {
  std::mt19937 rng(11);
  std::normal_distribution<double> noise(0.0, 0.05);
  const int n = 20;
  std::vector<Eigen::Matrix3d> r(n);
  std::vector<Eigen::Vector3d> t(n);
  std::string text;
  char line[512];
  for (int i = 0; i < n; ++i) {
    const double a = M_PI / 4 * i;
    r[i] = Eigen::AngleAxisd(a + M_PI / 2, Eigen::Vector3d::UnitZ()).matrix();
    t[i] = Eigen::Vector3d((3 + 0.1 * i) * std::cos(a),
                           (3 + 0.1 * i) * std::sin(a), dim == 3 ? 0.2 * i : 0);
    if (dim == 2) {
      std::snprintf(line, sizeof(line), "VERTEX_SE2 %d %.17g %.17g %.17g\n", i,
                    t[i].x(), t[i].y(), a + M_PI / 2);
    } else {
      const Eigen::Quaterniond q(r[i]);
      std::snprintf(line, sizeof(line),
                    "VERTEX_SE3:QUAT %d %.17g %.17g %.17g %.17g %.17g %.17g "
                    "%.17g\n",
                    i, t[i].x(), t[i].y(), t[i].z(), q.x(), q.y(), q.z(),
                    q.w());
    }
    text += line;
  }
  bool first = true;
  const auto edge = [&](int i, int j) {
    Eigen::Vector3d dt = r[i].transpose() * (t[j] - t[i]);
    Eigen::Vector3d phi(noise(rng), noise(rng), noise(rng));
    for (int k = 0; k < 3; ++k) dt(k) += noise(rng);
    if (dim == 2) {
      const double dtheta = M_PI / 4 * (j - i) + phi.z();
      std::snprintf(line, sizeof(line), "EDGE_SE2 %d %d %.17g %.17g %.17g %s\n",
                    i, j, dt.x(), dt.y(), dtheta,
                    first ? "100 0 150 100 0 100" : "50 0 0 50 0 200");
    } else {
      const Eigen::Quaterniond q(
          r[i].transpose() * r[j] *
          Eigen::AngleAxisd(phi.norm(), phi.normalized()).matrix());
      std::snprintf(
          line, sizeof(line),
          "EDGE_SE3:QUAT %d %d %.17g %.17g %.17g %.17g %.17g %.17g %.17g %s\n",
          i, j, dt.x(), dt.y(), dt.z(), q.x(), q.y(), q.z(), q.w(),
          first ? "100 0 0 150 0 0 100 0 0 150 0 100 0 0 150 100 0 0 100 0 100"
                : "50 0 0 0 0 0 50 0 0 0 0 50 0 0 0 200 0 0 200 0 200");
    }
    first = false;
    text += line;
  };
  for (int i = 0; i + 1 < n; ++i) edge(i, i + 1);
  for (int i = 0; i + 8 < n; ++i) edge(i, i + 8);
  return text;
}

// The smallest sinc^2(theta / 2) over the edges at `poses`, theta the angle
// of R_j^T R_i R_ij: s in s chi2 <= F <= chi2 (IsotropicInformation).
double SmallestSincSquared(const IsotropicGraph& graph,
                           const IsotropicPoses& poses) {
  double smallest = 1.0;
  for (const IsotropicEdge& e : graph.edges) {
    const double half = Eigen::AngleAxisd(poses.rotations[e.j].transpose() *
                                          poses.rotations[e.i] * e.rotation)
                            .angle() /
                        2;
    if (half > 0) {
      smallest = std::min(smallest, std::pow(std::sin(half) / half, 2));
    }
  }
  return smallest;
}

class IsotropicPgo : public ::testing::TestWithParam<int> {};

// pgo under the isotropic information solves the certificate's problem to
// second order: at its optimum F <= chi2 = 2 cost <= F / s exactly, and its
// chi2 is within a factor 1 / s(argmin F) of the certified F*, on a graph
// that the file's own information would not let pgo solve.
TEST_P(IsotropicPgo, FinalCostIsTheCertifiedFToSecondOrder) {
  const int dim = GetParam();
  G2oReadOptions read;
  read.accept_block_positive_definite = true;
  std::istringstream in(NoisyHelix(dim));
  std::vector<std::string> warnings;
  const G2oGraph g2o = ReadG2o(in, "helix.g2o", read, &warnings);
  ASSERT_EQ(warnings.size(), 1u);
  PoseGraphOptions options;
  options.read = read;
  G2oGraph optimized;
  // The file's matrix is refused where pgo would use all of it.
  EXPECT_THROW(OptimizeG2o(g2o, options, &optimized), InputError);
  options.weights = InformationWeights::kIsotropic;
  CertifyOptions certify;
  certify.solve_from_pgo_start = true;
  const CertifiedPoseGraph certified =
      OptimizeG2oCertified(g2o, options, certify, &optimized);
  const CertificationResult& c = certified.certificate.staircase;
  ASSERT_TRUE(c.certified);
  EXPECT_TRUE(certified.same_optimum);
  // The optimized graph keeps the file's matrices.
  EXPECT_EQ(optimized.edges[0].information, g2o.edges[0].information);

  const IsotropicGraph isotropic = IsotropicGraphFromG2o(g2o);
  const IsotropicPoses refined = IsotropicGraphFromG2o(optimized).file_poses;
  const double chi2 = 2 * certified.refined.solve.final_cost;
  const double f_refined = IsotropicObjective(isotropic, refined);
  // At the same poses the inequalities are exact: rounding only.
  EXPECT_LE(f_refined, chi2 * (1 + 1e-12));
  EXPECT_GE(f_refined,
            SmallestSincSquared(isotropic, refined) * chi2 * (1 - 1e-12));
  // At the optima, F* <= chi2* <= F* / s; the slack 1e-8 covers the
  // convergence of the staircase (relative gap below 1e-9) and of pgo's
  // solve (function tolerance 1e-10).
  const double s = SmallestSincSquared(isotropic, c.rounded);
  EXPECT_GE(f_refined, c.f_sdp * (1 - 1e-8));
  EXPECT_GE(chi2, c.f_sdp * (1 - 1e-8));
  EXPECT_LE(chi2, c.f_rounded / s * (1 + 1e-8));
  // The residual angles of this noise keep the factor near 1: 1 / s - 1 is
  // about theta_max^2 / 12.
  EXPECT_LT(1 / s - 1, 2e-3) << "s " << s;
  EXPECT_GT(chi2, c.f_rounded);
}

INSTANTIATE_TEST_SUITE_P(TwoAndThreeD, IsotropicPgo, ::testing::Values(2, 3),
                         [](const ::testing::TestParamInfo<int>& info) {
                           return std::to_string(info.param) + "D";
                         });

struct Reference {
  const char* file;
  // SE-Sync's printed F and its direct F at its defaults, and its printed F
  // run to convergence (docs/THEORY.md section 8).
  double printed;
  double direct;
  double converged;
};

class BenchmarkCertification : public ::testing::TestWithParam<Reference> {};

TEST_P(BenchmarkCertification, CertifiesAtRankFiveWithSeSyncsValue) {
  const Reference reference = GetParam();
  const std::string relative = std::string("g2o/") + reference.file + ".g2o";
  if (!testing::HasDataFile(relative)) {
    GTEST_SKIP() << testing::DataFile(relative) << " is absent";
  }
  std::vector<std::string> warnings;
  // cubicle's full information matrices are not all positive definite;
  // their blocks, all the weights use, are.
  G2oReadOptions read;
  read.accept_block_positive_definite = true;
  const G2oGraph g2o = ReadG2o(testing::DataFile(relative), read, &warnings);
  // SE-Sync's own measured rotations, to compare with its numbers.
  const IsotropicGraph graph =
      IsotropicGraphFromG2o(g2o, MeasuredRotation::kRawQuaternion);
  const VertexCertificate certificate = CertifyVertices(graph, {});
  const CertificationResult& result = certificate.staircase;
  EXPECT_TRUE(result.certified);
  EXPECT_EQ(result.rank, 5);
  EXPECT_LT(std::abs(result.relative_gap), 1e-9);
  // The certified bound is below SE-Sync's direct value: nothing attains
  // less than the global minimum.
  EXPECT_LE(result.f_sdp, reference.direct * (1 + 1e-12));
  const double printed = SeSyncPrintedObjective(graph, result.rounded);
  // SE-Sync run to convergence (gradient norm 1e-9) certifies suboptimality
  // bounds of at most 1.5e-10 relative on these graphs, and this solve stops
  // at a gradient of 1e-6 relative to its start, whose effect on F is
  // quadratic in it: 1e-8 leaves room for both.
  EXPECT_NEAR(printed, reference.converged, 1e-8 * reference.converged);
  // SE-Sync's defaults stop its rank-5 solve at an absolute gradient norm of
  // 1e-2: 4e-9 to 1e-8 relative above the optimum on these graphs, within the
  // 1e-6 asked of lieslam, except on parking-garage (the weakest rotation
  // weights), where the default's value is no minimum: our rounded poses
  // attain less by more than 1e-6 (docs/THEORY.md section 8, erratum).
  const bool default_stops_early =
      std::string(reference.file) == "parking-garage";
  if (default_stops_early) {
    EXPECT_GT(reference.printed, printed * (1 + 1e-6));
    EXPECT_GT(reference.direct, result.f_rounded * (1 + 1e-6));
  } else {
    EXPECT_NEAR(printed, reference.printed, 1e-6 * reference.printed);
    if (std::isfinite(reference.direct)) {
      EXPECT_NEAR(result.f_rounded, reference.direct,
                  1e-6 * reference.direct);
    }
  }
}

INSTANTIATE_TEST_SUITE_P(
    SeSyncValues, BenchmarkCertification,
    ::testing::Values(
        Reference{"sphere2500", 1687.005678356551, 1687.0058277527221,
                  1687.0056711262039},
        Reference{"parking-garage", 1.2624854166292798, 1.2625255126741555,
                  1.2624841351113973},
        Reference{"smallGrid3D", 1025.3980207479692, 1025.3980521559952,
                  1025.3980207410877},
        Reference{"intel", 52.348227593278679, 52.348227593744078,
                  52.348227286001816},
        Reference{"MIT", 61.154116091934966, 61.154116091797036,
                  61.154115524781446},
        Reference{"manhattan", 6431.3913895298829,
                  std::numeric_limits<double>::infinity(), 6431.3913872069206},
        Reference{"cubicle", 717.13404327799537,
                  std::numeric_limits<double>::infinity(), 717.13403923867668},
        Reference{"tinyGrid3D", 18.51938687307435,
                  std::numeric_limits<double>::infinity(),
                  18.519386832583422}),
    [](const ::testing::TestParamInfo<Reference>& info) {
      std::string name = info.param.file;
      for (char& c : name) {
        if (c == '-') c = '_';
      }
      return name;
    });

}  // namespace
}  // namespace lieslam
