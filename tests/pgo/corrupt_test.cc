// Injected loop-closure outliers (lieslam/pgo/corrupt.h): both modes on a
// small 3D and 2D graph, determinism for a seed, the drawn edges' shape (not
// consecutive, the file's loop-closure information, a unit quaternion,
// translations within the extent), and the refusals in words; the command
// end to end.
#include "lieslam/pgo/corrupt.h"

#include <cmath>
#include <fstream>
#include <limits>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "lieslam/io/input_error.h"
#include "testing/command_line.h"

namespace lieslam {
namespace {

using ::testing::HasSubstr;

// A ring of n poses (3D or 2D) with odometry and loop closures from every
// third pose back three steps.
std::string RingText(int n, bool three_d) {
  std::ostringstream text;
  for (int i = 0; i < n; ++i) {
    const double a = 2 * M_PI * i / n;
    if (three_d) {
      text << "VERTEX_SE3:QUAT " << i << " " << 10 * std::cos(a) << " "
           << 10 * std::sin(a) << " " << 0.1 * i << " 0 0 0 1\n";
    } else {
      text << "VERTEX_SE2 " << i << " " << 10 * std::cos(a) << " "
           << 10 * std::sin(a) << " " << a << "\n";
    }
  }
  const auto edge = [&](int i, int j) {
    if (three_d) {
      text << "EDGE_SE3:QUAT " << i << " " << j
           << " 1 0 0 0 0 0 1 100 0 0 0 0 0 100 0 0 0 0 100 0 0 0 400 0 0 "
              "400 0 400\n";
    } else {
      text << "EDGE_SE2 " << i << " " << j << " 1 0 0 100 0 0 100 0 400\n";
    }
  };
  for (int i = 0; i + 1 < n; ++i) edge(i, i + 1);
  for (int i = 3; i < n; i += 3) edge(i, i - 3);
  return text.str();
}

G2oGraph Ring(int n, bool three_d) {
  std::istringstream in(RingText(n, three_d));
  std::vector<std::string> warnings;
  return ReadG2o(in, "ring.g2o", G2oReadOptions(), &warnings);
}

int CountLoopClosures(const G2oGraph& graph) {
  int count = 0;
  for (const G2oEdge& e : graph.edges) count += IsLoopClosure(e) ? 1 : 0;
  return count;
}

TEST(Corrupt, AddsDrawnLoopClosuresWithTheFilesInformation) {
  for (const bool three_d : {true, false}) {
    const G2oGraph graph = Ring(60, three_d);
    const int loop_closures = CountLoopClosures(graph);
    ASSERT_EQ(loop_closures, 19);
    CorruptionOptions options;
    options.fraction = 0.5;
    options.seed = 7;
    const Corruption c = CorruptLoopClosures(graph, options);
    EXPECT_EQ(c.loop_closures, 19);
    ASSERT_EQ(c.outliers.size(), 10u);  // round(0.5 x 19)
    ASSERT_EQ(c.graph.edges.size(), graph.edges.size() + 10);
    for (size_t k = 0; k < c.outliers.size(); ++k) {
      EXPECT_EQ(c.outliers[k], static_cast<int>(graph.edges.size() + k));
      const G2oEdge& e = c.graph.edges[c.outliers[k]];
      EXPECT_TRUE(IsLoopClosure(e));
      EXPECT_NE(e.vertices[0], e.vertices[1]);
      EXPECT_EQ(e.information, graph.edges[59].information);
      if (three_d) {
        EXPECT_NEAR(e.measurement.tail<4>().norm(), 1.0, 1e-12);
        EXPECT_LE(std::abs(e.measurement(2)), 0.1 * 59);
      } else {
        EXPECT_LT(std::abs(e.measurement(2)), M_PI + 1e-12);
      }
      // The ring spans 20 m in x and y.
      EXPECT_LE(std::abs(e.measurement(0)), 20.0 + 1e-9);
      EXPECT_LE(std::abs(e.measurement(1)), 20.0 + 1e-9);
    }
  }
}

TEST(Corrupt, ReplacesDistinctLoopClosuresKeepingIdsAndInformation) {
  const G2oGraph graph = Ring(60, true);
  CorruptionOptions options;
  options.fraction = 0.3;
  options.mode = CorruptionMode::kReplace;
  const Corruption c = CorruptLoopClosures(graph, options);
  ASSERT_EQ(c.graph.edges.size(), graph.edges.size());
  ASSERT_EQ(c.outliers.size(), 6u);  // round(0.3 x 19)
  const std::set<int> distinct(c.outliers.begin(), c.outliers.end());
  EXPECT_EQ(distinct.size(), c.outliers.size());
  for (size_t e = 0; e < graph.edges.size(); ++e) {
    const bool outlier = distinct.count(static_cast<int>(e)) > 0;
    EXPECT_EQ(c.graph.edges[e].vertices, graph.edges[e].vertices);
    EXPECT_EQ(c.graph.edges[e].information, graph.edges[e].information);
    EXPECT_EQ(c.graph.edges[e].measurement == graph.edges[e].measurement,
              !outlier)
        << "edge " << e;
    if (outlier) {
      EXPECT_TRUE(IsLoopClosure(graph.edges[e]));
    }
  }
}

TEST(Corrupt, IsDeterministicForASeedAndDiffersAcrossSeeds) {
  const G2oGraph graph = Ring(60, true);
  for (const CorruptionMode mode : {CorruptionMode::kAdd, CorruptionMode::kReplace}) {
    CorruptionOptions options;
    options.fraction = 0.5;
    options.mode = mode;
    const Corruption a = CorruptLoopClosures(graph, options);
    const Corruption b = CorruptLoopClosures(graph, options);
    options.seed = 2;
    const Corruption other = CorruptLoopClosures(graph, options);
    ASSERT_EQ(a.outliers, b.outliers);
    bool differs = a.outliers != other.outliers;
    for (size_t k = 0; k < a.outliers.size(); ++k) {
      const G2oEdge& ea = a.graph.edges[a.outliers[k]];
      EXPECT_EQ(ea.vertices, b.graph.edges[b.outliers[k]].vertices);
      EXPECT_EQ(ea.measurement, b.graph.edges[b.outliers[k]].measurement);
      if (k < other.outliers.size()) {
        differs = differs ||
                  ea.measurement != other.graph.edges[other.outliers[k]].measurement;
      }
    }
    EXPECT_TRUE(differs) << CorruptionModeName(mode);
  }
}

TEST(Corrupt, ZeroOutliersLeavesTheGraphAlone) {
  const G2oGraph graph = Ring(30, false);
  CorruptionOptions options;
  options.fraction = 0.0;
  const Corruption c = CorruptLoopClosures(graph, options);
  EXPECT_TRUE(c.outliers.empty());
  EXPECT_EQ(c.graph.edges.size(), graph.edges.size());
}

TEST(Corrupt, RefusesFractionsOutsideTheUnitIntervalAndGraphsWithoutLoops) {
  const G2oGraph graph = Ring(30, true);
  for (const double fraction :
       {-0.1, 1.0, 1.5, std::numeric_limits<double>::quiet_NaN()}) {
    CorruptionOptions options;
    options.fraction = fraction;
    try {
      CorruptLoopClosures(graph, options);
      FAIL() << "accepted " << fraction;
    } catch (const std::invalid_argument& e) {
      EXPECT_THAT(e.what(), HasSubstr("--outliers must be a fraction of the "
                                      "loop closures in [0, 1)"));
    }
  }
  G2oGraph chain = Ring(10, true);
  chain.edges.resize(9);  // odometry only
  try {
    CorruptLoopClosures(chain, CorruptionOptions());
    FAIL() << "corrupted a graph without loop closures";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("ring.g2o: no loop closures"));
  }
  EXPECT_THROW(ParseCorruptionMode("swap"), std::invalid_argument);
}

TEST(CorruptCommand, WritesTheGraphAndTheListOrNeither) {
  const std::string dir = testing::MakeTestDirectory();
  std::ofstream(dir + "/ring.g2o") << RingText(60, true);
  const std::string args = "corrupt " + dir + "/ring.g2o --outliers=0.5 "
                           "--seed=3 --output=" + dir + "/out.g2o --truth=" +
                           dir + "/list.csv";
  testing::CommandResult r = testing::RunLieslam(args, dir);
  ASSERT_EQ(r.exit_status, 0) << r.out << r.err;
  const std::string list = testing::ReadText(dir + "/list.csv");
  EXPECT_THAT(list, HasSubstr("index,from,to\n"));
  EXPECT_THAT(list, HasSubstr("mode add, fraction 0.5 of 19 loop closures, seed 3"));
  EXPECT_THAT(r.out, HasSubstr("corrupt: 10 outliers (add) among 19 loop closures"));
  const std::string first = testing::ReadText(dir + "/out.g2o");
  r = testing::RunLieslam(args, dir);
  ASSERT_EQ(r.exit_status, 0);
  EXPECT_EQ(testing::ReadText(dir + "/out.g2o"), first) << "not deterministic";

  r = testing::RunLieslam("corrupt data/g2o/intel-cut.g2o --outliers=0.2 "
                          "--output=" + dir + "/chain.g2o --truth=" + dir +
                              "/chain.csv",
                          dir);
  EXPECT_EQ(r.exit_status, 1);
  EXPECT_THAT(r.err, HasSubstr("data/g2o/intel-cut.g2o: no loop closures"));
  EXPECT_FALSE(std::ifstream(dir + "/chain.g2o").good());
  EXPECT_FALSE(std::ifstream(dir + "/chain.csv").good());

  // A file without vertex lines (the ring's edges only) is written without
  // them, and its extent comes from chordal estimates.
  {
    std::ofstream edges_only(dir + "/edges.g2o");
    std::istringstream ring(RingText(60, true));
    std::string line;
    while (std::getline(ring, line)) {
      if (line.rfind("EDGE", 0) == 0) edges_only << line << "\n";
    }
  }
  r = testing::RunLieslam("corrupt " + dir + "/edges.g2o --outliers=0.5 --output=" +
                              dir + "/edges_out.g2o --truth=" + dir +
                              "/edges.csv",
                          dir);
  ASSERT_EQ(r.exit_status, 0) << r.out << r.err;
  const std::string edges_out = testing::ReadText(dir + "/edges_out.g2o");
  EXPECT_EQ(edges_out.find("VERTEX"), std::string::npos);
  EXPECT_THAT(r.out, HasSubstr("10 outliers (add) among 19 loop closures"));

  r = testing::RunLieslam("corrupt " + dir + "/ring.g2o --output=" + dir +
                              "/same --truth=" + dir + "/same",
                          dir);
  EXPECT_EQ(r.exit_status, 2);
  EXPECT_THAT(r.err, HasSubstr("--output and --truth name the same file"));

  r = testing::RunLieslam("corrupt " + dir + "/ring.g2o --outliers=1 --output=" +
                              dir + "/x.g2o --truth=" + dir + "/x.csv",
                          dir);
  EXPECT_EQ(r.exit_status, 2);
  EXPECT_THAT(r.err, HasSubstr("in [0, 1), got 1"));
}

}  // namespace
}  // namespace lieslam
