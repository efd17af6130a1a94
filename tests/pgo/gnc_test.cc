// Graduated non-convexity (lieslam/pgo/gnc.h) and its pose-graph solve: the
// chi-squared quantile against tabulated values, the TLS and GM weights
// against their definitions, the schedule; on a ring with exact
// measurements and injected loop closures, every outlier rejected and the
// outlier-free map recovered; without outliers, the plain solution; the
// edge report, the written graph, the known-inlier list and the refusals.
#include "lieslam/pgo/gnc.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <set>
#include <sstream>
#include <string>
#include <tuple>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "lieslam/io/input_error.h"
#include "lieslam/pgo/corrupt.h"
#include "lieslam/pgo/pose_graph.h"
#include "lieslam/solver/chi_squared.h"
#include "testing/command_line.h"
#include "testing/data_folder.h"

namespace lieslam {
namespace {

using ::testing::HasSubstr;

TEST(ChiSquared, QuantilesMatchTables) {
  // Reference values to 15 digits from the inverse regularized gamma
  // function; the bisection's relative 1e-12 bounds the difference.
  EXPECT_NEAR(ChiSquaredQuantile(1, 0.95), 3.84145882069412, 1e-11);
  EXPECT_NEAR(ChiSquaredQuantile(2, 0.99), 9.21034037197618, 1e-11);
  EXPECT_NEAR(ChiSquaredQuantile(3, 0.99), 11.3448667301444, 1e-11);
  EXPECT_NEAR(ChiSquaredQuantile(6, 0.99), 16.8118938297709, 1e-10);
  EXPECT_NEAR(ChiSquaredQuantile(6, 0.5), 5.34812062744712, 1e-11);
  // Two degrees of freedom: P = 1 - exp(-x/2) in closed form, on both
  // sides of the series / continued-fraction switch at x = 4.
  for (const double x : {0.1, 1.0, 3.9, 4.1, 20.0, 60.0}) {
    EXPECT_NEAR(ChiSquaredCdf(2, x), 1 - std::exp(-x / 2), 1e-14) << x;
  }
  EXPECT_THROW(ChiSquaredQuantile(3, 1.0), std::invalid_argument);
  EXPECT_THROW(ChiSquaredQuantile(0, 0.5), std::invalid_argument);
}

TEST(GncWeight, TruncatedLeastSquaresMinimizesItsOuterProblem) {
  // The TLS weight is argmin over w in [0, 1] of w chi2 + c2 mu (1 - w) /
  // (mu + w) (Yang et al.'s Black-Rangarajan duality); a grid of 1e5 points
  // finds the minimizer to 1e-5.
  const double c2 = 11.34;
  for (const double mu : {1e-3, 0.1, 1.0, 10.0}) {
    for (const double chi2 : {0.01, 1.0, 5.0, 11.0, 12.0, 50.0, 1e4}) {
      double best_w = 0;
      double best = std::numeric_limits<double>::infinity();
      for (int k = 0; k <= 100000; ++k) {
        const double w = k / 100000.0;
        const double value = w * chi2 + c2 * mu * (1 - w) / (mu + w);
        if (value < best) best = value, best_w = w;
      }
      EXPECT_NEAR(GncWeight(GncSurrogate::kTruncatedLeastSquares, chi2, c2, mu),
                  best_w, 2e-5)
          << "mu " << mu << " chi2 " << chi2;
    }
  }
  // Exactly 1 and 0 outside the band, continuous at its ends.
  const double mu = 0.5;
  EXPECT_EQ(GncWeight(GncSurrogate::kTruncatedLeastSquares, 1.0, 9.0, mu), 1);
  EXPECT_EQ(GncWeight(GncSurrogate::kTruncatedLeastSquares, 28.0, 9.0, mu), 0);
  EXPECT_NEAR(GncWeight(GncSurrogate::kTruncatedLeastSquares,
                        mu / (mu + 1) * 9.0 * (1 + 1e-9), 9.0, mu),
              1, 1e-8);
  EXPECT_NEAR(GncWeight(GncSurrogate::kTruncatedLeastSquares,
                        (mu + 1) / mu * 9.0 * (1 - 1e-9), 9.0, mu),
              0, 1e-8);
}

TEST(GncWeight, GemanMcClureAndTheSchedule) {
  // w = (mu c2 / (chi2 + mu c2))^2, the derivative of the surrogate
  // mu c2 chi2 / (mu c2 + chi2) with respect to chi2.
  const double c2 = 9.0, mu = 3.0, chi2 = 20.0;
  const double h = 1e-4;
  const auto rho = [&](double s) { return mu * c2 * s / (mu * c2 + s); };
  EXPECT_NEAR(GncWeight(GncSurrogate::kGemanMcClure, chi2, c2, mu),
              (rho(chi2 + h) - rho(chi2 - h)) / (2 * h), 1e-8);
  EXPECT_DOUBLE_EQ(GncInitialMu(GncSurrogate::kGemanMcClure, 50.0), 100.0);
  EXPECT_DOUBLE_EQ(GncInitialMu(GncSurrogate::kTruncatedLeastSquares, 50.0),
                   1 / 99.0);
  EXPECT_DOUBLE_EQ(GncNextMu(GncSurrogate::kGemanMcClure, 1.2, 1.4), 1.0);
  EXPECT_DOUBLE_EQ(GncNextMu(GncSurrogate::kTruncatedLeastSquares, 1.0, 1.4),
                   1.4);
}

// A 2D ring of n poses of radius 10 with odometry and loop closures from
// every pose to the one five back; measurements exact, or perturbed by
// Gaussian noise of the information's standard deviations (sigma_scale 1).
G2oGraph Ring(int n, double sigma_scale, std::uint64_t seed) {
  std::vector<Eigen::Vector3d> poses;  // x, y, heading
  for (int i = 0; i < n; ++i) {
    const double a = 2 * M_PI * i / n;
    poses.emplace_back(10 * std::cos(a), 10 * std::sin(a), a + M_PI / 2);
  }
  std::mt19937_64 random(seed);
  std::normal_distribution<double> normal;
  std::ostringstream text;
  text.precision(17);
  for (int i = 0; i < n; ++i) {
    text << "VERTEX_SE2 " << i << " " << poses[i].x() << " " << poses[i].y()
         << " " << std::remainder(poses[i].z(), 2 * M_PI) << "\n";
  }
  const auto edge = [&](int i, int j) {
    const double c = std::cos(poses[i].z()), s = std::sin(poses[i].z());
    const Eigen::Vector2d d = poses[j].head<2>() - poses[i].head<2>();
    text << "EDGE_SE2 " << i << " " << j << " "
         << c * d.x() + s * d.y() + 0.1 * sigma_scale * normal(random) << " "
         << -s * d.x() + c * d.y() + 0.1 * sigma_scale * normal(random) << " "
         << std::remainder(poses[j].z() - poses[i].z(), 2 * M_PI) +
                0.05 * sigma_scale * normal(random)
         << " 100 0 0 100 0 400\n";
  };
  for (int i = 0; i + 1 < n; ++i) edge(i, i + 1);
  for (int i = 5; i < n; ++i) edge(i, i - 5);
  std::istringstream in(text.str());
  std::vector<std::string> warnings;
  return ReadG2o(in, "ring.g2o", G2oReadOptions(), &warnings);
}

PoseGraphOptions Gnc(GncSurrogate surrogate, KnownInliers known) {
  PoseGraphOptions options;
  GncOptions gnc;
  gnc.surrogate = surrogate;
  gnc.known = known;
  options.gnc = gnc;
  return options;
}

double PositionRms(const G2oGraph& a, const G2oGraph& b) {
  double sum = 0;
  for (size_t i = 0; i < a.vertices.size(); ++i) {
    sum += (a.vertices[i].estimate.head<2>() - b.vertices[i].estimate.head<2>())
               .squaredNorm();
  }
  return std::sqrt(sum / a.vertices.size());
}

class GncRing : public ::testing::TestWithParam<GncSurrogate> {};

TEST_P(GncRing, RejectsEveryOutlierAndRecoversTheMap) {
  const G2oGraph clean = Ring(60, 0.0, 1);
  G2oGraph reference;
  OptimizeG2o(clean, PoseGraphOptions(), &reference);
  for (const double fraction : {0.1, 0.5}) {
    CorruptionOptions corruption_options;
    corruption_options.fraction = fraction;
    const Corruption corruption = CorruptLoopClosures(clean, corruption_options);
    const std::set<int> outliers(corruption.outliers.begin(),
                                 corruption.outliers.end());
    ASSERT_FALSE(outliers.empty());
    G2oGraph solved;
    const PoseGraphSummary summary = OptimizeG2o(
        corruption.graph, Gnc(GetParam(), KnownInliers::kOdometry), &solved);
    ASSERT_TRUE(summary.gnc);
    EXPECT_TRUE(summary.gnc->converged);
    for (const EdgeOutcome& o : summary.edges) {
      EXPECT_EQ(o.inlier, outliers.count(o.index) == 0) << "edge " << o.index;
      EXPECT_EQ(o.known, IsOdometry(corruption.graph.edges[o.index]));
    }
    EXPECT_EQ(summary.gnc->rejected_loop_closures,
              static_cast<int>(outliers.size()));
    // Exact measurements: the inliers' solution is the truth, to the
    // solver's tolerance (1e-6 m on a ring of radius 10).
    EXPECT_LT(PositionRms(solved, reference), 1e-6) << fraction;
  }
}

TEST_P(GncRing, WithoutOutliersReturnsThePlainSolution) {
  // Noise at 0.3 of the information's deviations: at 1, about 1% of the
  // edges would exceed the 0.99 quantile and be rejected, as they should.
  const G2oGraph noisy = Ring(60, 0.3, 2);
  G2oGraph plain_graph;
  const PoseGraphSummary plain =
      OptimizeG2o(noisy, PoseGraphOptions(), &plain_graph);
  for (const KnownInliers known : {KnownInliers::kNone, KnownInliers::kOdometry}) {
    G2oGraph gnc_graph;
    const PoseGraphSummary gnc =
        OptimizeG2o(noisy, Gnc(GetParam(), known), &gnc_graph);
    EXPECT_EQ(gnc.gnc->rejected_edges, 0);
    // Both stop at the same minimum: the final solve over all edges, with
    // function tolerance 1e-10, from GNC's estimate.
    EXPECT_NEAR(gnc.solve.final_cost, plain.solve.final_cost,
                1e-9 * plain.solve.final_cost);
  }
}

TEST(GncVarianceFactor, MeasuresTheNoiseAgainstTheInformation) {
  // Noise at k times the information's deviations: the inliers' chi2 per
  // degree of freedom is about k^2. 115 edges of 3 residuals less 59 free
  // poses of 3 leave 168 degrees of freedom, so the estimate's relative
  // deviation is sqrt(2/168) = 0.11; the bands are 3.5 of them (the
  // measurements are a fixed draw, so the check is deterministic).
  for (const auto& [scale, low, high] :
       {std::tuple{1.0, 0.6, 1.4}, std::tuple{0.3, 0.054, 0.126}}) {
    G2oGraph out;
    const PoseGraphSummary summary = OptimizeG2o(
        Ring(60, scale, 2),
        Gnc(GncSurrogate::kTruncatedLeastSquares, KnownInliers::kOdometry),
        &out);
    EXPECT_GT(summary.gnc->variance_factor, low) << scale;
    EXPECT_LT(summary.gnc->variance_factor, high) << scale;
  }
}

INSTANTIATE_TEST_SUITE_P(Surrogates, GncRing,
                         ::testing::Values(GncSurrogate::kTruncatedLeastSquares,
                                           GncSurrogate::kGemanMcClure),
                         [](const auto& info) {
                           return std::string(GncSurrogateName(info.param));
                         });

// 0.5 sum_i min(chi2_i, c_i^2): the objective GNC-TLS minimizes.
double TruncatedCost(const std::vector<EdgeOutcome>& edges) {
  double cost = 0;
  for (const EdgeOutcome& o : edges) cost += 0.5 * std::min(o.chi2, o.threshold);
  return cost;
}

TEST(GncBenchmarkGraphs, WithoutOutliersGncIsThePlainSolveOrBetterTruncated) {
  for (const char* name : {"intel", "MIT", "smallGrid3D", "manhattan"}) {
    const std::string relative = std::string("g2o/") + name + ".g2o";
    if (!testing::HasDataFile(relative)) {
      GTEST_SKIP() << testing::DataFile(relative) << " is absent";
    }
    std::vector<std::string> warnings;
    const G2oGraph graph =
        ReadG2o(testing::DataFile(relative), G2oReadOptions(), &warnings);
    G2oGraph out;
    const PoseGraphSummary plain = OptimizeG2o(graph, PoseGraphOptions(), &out);
    const PoseGraphSummary gnc = OptimizeG2o(
        graph, Gnc(GncSurrogate::kTruncatedLeastSquares, KnownInliers::kOdometry),
        &out);
    if (gnc.gnc->rejected_edges == 0) {
      EXPECT_NEAR(gnc.solve.final_cost, plain.solve.final_cost,
                  1e-9 * plain.solve.final_cost)
          << name;
    } else {
      // smallGrid3D (1 loop closure) and manhattan (37): GNC's map without
      // them has the lower truncated cost, so the rejections are the TLS
      // objective's, not a failure to reach the plain minimum.
      EXPECT_LT(TruncatedCost(gnc.edges), TruncatedCost(plain.edges)) << name;
    }
    if (std::string(name) == "intel" || std::string(name) == "MIT") {
      EXPECT_EQ(gnc.gnc->rejected_edges, 0) << name;
    }
  }
}

TEST(EdgeIndices, ReadsTheCorruptListAndRefusesInWords) {
  const std::string directory = testing::MakeTestDirectory();
  const std::string path = directory + "/list.csv";
  testing::WriteText(path, "# comment\nindex,from,to\n4,1,7\n\n2,0,5\n4,1,7\n");
  EXPECT_EQ(ReadEdgeIndices(path, 10), (std::vector<int>{2, 4}));
  testing::WriteText(path, "3\nx7\n");
  try {
    ReadEdgeIndices(path, 10);
    FAIL() << "no error";
  } catch (const InputError& error) {
    EXPECT_THAT(error.what(), HasSubstr("list.csv:2: expected an edge index"));
  }
  testing::WriteText(path, "3\n12\n");
  try {
    ReadEdgeIndices(path, 10);
    FAIL() << "no error";
  } catch (const InputError& error) {
    EXPECT_THAT(error.what(), HasSubstr("list.csv:2: edge index 12 is outside"));
  }
}

TEST(EdgeIndices, AStreamReadsAsTheFileAndIsNamedInTheMessages) {
  std::istringstream list("index,from,to\n7 1 8\n\t3\n# 9\n7\n");
  EXPECT_EQ(ReadEdgeIndices(list, "known", 10), (std::vector<int>{3, 7}));
  std::istringstream outside("1\n\n-1\n");
  try {
    ReadEdgeIndices(outside, "known", 10);
    FAIL() << "no error";
  } catch (const InputError& error) {
    EXPECT_STREQ(error.what(),
                 "known:3: edge index -1 is outside the graph's 10 edges "
                 "(0-based)");
  }
}

TEST(GncCommand, ReportOutputAndRefusals) {
  const std::string directory = testing::MakeTestDirectory();
  const G2oGraph clean = Ring(60, 0.0, 1);
  CorruptionOptions corruption_options;
  corruption_options.fraction = 0.3;
  const Corruption corruption = CorruptLoopClosures(clean, corruption_options);
  const std::string input = directory + "/ring.g2o";
  WriteG2oFile(corruption.graph, input, "");
  const std::string known = directory + "/known.txt";
  std::string known_text;
  for (size_t e = 0; e < corruption.graph.edges.size(); ++e) {
    if (IsOdometry(corruption.graph.edges[e])) {
      known_text += std::to_string(e) + "\n";
    }
  }
  testing::WriteText(known, known_text);
  const int outliers = static_cast<int>(corruption.outliers.size());
  const testing::CommandResult run = testing::RunLieslam(
      "pgo " + input + " --robust=gnc_tls --known_inliers=" + known +
          " --edge_report=" + directory + "/report.csv --output=" + directory +
          "/out.g2o",
      directory);
  ASSERT_EQ(run.exit_status, 0) << run.err;
  EXPECT_THAT(run.out, HasSubstr("rejected " + std::to_string(outliers) +
                                 " (of " +
                                 std::to_string(corruption.loop_closures +
                                                outliers) +
                                 ")"));
  const std::string report = testing::ReadText(directory + "/report.csv");
  EXPECT_THAT(report,
              HasSubstr("index,from,to,tag,chi2,threshold,weight,inlier,known"));
  std::vector<std::string> warnings;
  const G2oGraph written =
      ReadG2o(directory + "/out.g2o", G2oReadOptions(), &warnings);
  EXPECT_EQ(written.edges.size(), corruption.graph.edges.size() - outliers);

  const testing::CommandResult kept = testing::RunLieslam(
      "pgo " + input + " --robust=gnc_gm --known_inliers=odometry "
          "--keep_rejected --output=" + directory + "/kept.g2o",
      directory);
  ASSERT_EQ(kept.exit_status, 0) << kept.err;
  const std::string kept_text = testing::ReadText(directory + "/kept.g2o");
  size_t commented = 0;
  for (size_t at = kept_text.find("\n# EDGE_SE2"); at != std::string::npos;
       at = kept_text.find("\n# EDGE_SE2", at + 1)) {
    ++commented;
  }
  EXPECT_EQ(commented, static_cast<size_t>(outliers));

  const testing::CommandResult no_gnc = testing::RunLieslam(
      "pgo " + input + " --known_inliers=odometry", directory);
  EXPECT_EQ(no_gnc.exit_status, 2);
  EXPECT_THAT(no_gnc.err, HasSubstr("--known_inliers needs --robust=gnc_tls"));
  const testing::CommandResult bad_list = testing::RunLieslam(
      "pgo " + input + " --robust=gnc_tls --known_inliers=" + directory +
          "/missing.txt",
      directory);
  EXPECT_NE(bad_list.exit_status, 0);
  EXPECT_THAT(bad_list.err, HasSubstr("missing.txt: cannot open file"));
  const testing::CommandResult bad_probability = testing::RunLieslam(
      "pgo " + input + " --robust=gnc_tls --inlier_probability=1", directory);
  EXPECT_EQ(bad_probability.exit_status, 2);
}

}  // namespace
}  // namespace lieslam
