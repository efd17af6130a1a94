// lieslam certify and pgo --certify end to end: an exactly consistent graph's
// vertices are certified optimal (exit 0); the same graph with one vertex
// moved gets "certified: no" with a positive gap (exit 4); pgo --certify
// refines and writes it back to the optimum; bad input gets FILE:LINE
// messages and writes nothing; anisotropic information is warned about.
// (The staircase's rank limit is tested on the library, tests/pgo: the
// command's chordal start reaches the optimum at rank 2 on these graphs.)
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "testing/command_line.h"

namespace lieslam {
namespace {

using testing::FileExists;
using testing::MakeTestDirectory;
using testing::RunLieslam;
using testing::WriteText;

// A 2D ring of 8 poses on a circle of radius 3 with exact odometry and one
// exact loop closure; `moved` shifts vertex 3 by 0.5 m.
std::string ExactRing(bool moved) {
  const int n = 8;
  std::string text;
  char line[256];
  for (int i = 0; i < n; ++i) {
    const double a = 2 * M_PI * i / n;
    std::snprintf(line, sizeof(line), "VERTEX_SE2 %d %.17g %.17g %.17g\n", i,
                  3 * std::cos(a) + (moved && i == 3 ? 0.5 : 0.0),
                  3 * std::sin(a), a + M_PI / 2);
    text += line;
  }
  auto edge = [&](int i, int j) {
    const double ai = 2 * M_PI * i / n, aj = 2 * M_PI * j / n;
    const double dx = 3 * (std::cos(aj) - std::cos(ai));
    const double dy = 3 * (std::sin(aj) - std::sin(ai));
    const double ti = ai + M_PI / 2;
    std::snprintf(line, sizeof(line),
                  "EDGE_SE2 %d %d %.17g %.17g %.17g 10 0 0 10 0 100\n", i, j,
                  std::cos(ti) * dx + std::sin(ti) * dy,
                  -std::sin(ti) * dx + std::cos(ti) * dy, aj - ai);
    text += line;
  };
  for (int i = 0; i + 1 < n; ++i) edge(i, i + 1);
  edge(0, n - 1);
  return text;
}

TEST(CertifyCommand, ExactVerticesAreCertifiedAndMovedOnesAreNot) {
  const std::string dir = MakeTestDirectory();
  WriteText(dir + "/exact.g2o", ExactRing(false));
  const testing::CommandResult exact =
      RunLieslam("certify " + dir + "/exact.g2o", dir);
  EXPECT_EQ(exact.exit_status, 0) << exact.out << exact.err;
  EXPECT_NE(exact.out.find("certified: yes\n"), std::string::npos) << exact.out;
  EXPECT_NE(exact.out.find("bound: certified"), std::string::npos);
  EXPECT_NE(exact.out.find(": globally optimal"), std::string::npos);

  WriteText(dir + "/moved.g2o", ExactRing(true));
  const testing::CommandResult moved =
      RunLieslam("certify " + dir + "/moved.g2o", dir);
  EXPECT_EQ(moved.exit_status, 4) << moved.out << moved.err;
  EXPECT_NE(moved.out.find("certified: no\n"), std::string::npos) << moved.out;
  EXPECT_NE(moved.out.find("not globally optimal"), std::string::npos);
  // The moved vertex's cost: a positive gap, in the printed line.
  const size_t gap = moved.out.find("relative gap to F_SDP ");
  ASSERT_NE(gap, std::string::npos);
  EXPECT_GT(std::stod(moved.out.substr(gap + 22)), 0.0);
}

TEST(CertifyCommand, PgoCertifyWritesTheRefinedGraph) {
  const std::string dir = MakeTestDirectory();
  WriteText(dir + "/moved.g2o", ExactRing(true));
  const testing::CommandResult result = RunLieslam(
      "pgo " + dir + "/moved.g2o --certify --certify_compare --output " + dir +
          "/out.g2o",
      dir);
  EXPECT_EQ(result.exit_status, 0) << result.out << result.err;
  EXPECT_NE(result.out.find("certified: yes\n"), std::string::npos) << result.out;
  EXPECT_NE(result.out.find("the same optimum"), std::string::npos);
  // The trust region's work is printed.
  EXPECT_NE(result.out.find("staircase solver: trust_region, "), std::string::npos);
  EXPECT_TRUE(FileExists(dir + "/out.g2o"));
  // The refined vertices are the exact ring again: certified.
  const testing::CommandResult again =
      RunLieslam("certify " + dir + "/out.g2o", dir);
  EXPECT_EQ(again.exit_status, 0) << again.out;
}

TEST(CertifyCommand, BadInputAndBadFlags) {
  const std::string dir = MakeTestDirectory();
  const std::string input = dir + "/in.g2o";
  WriteText(input,
            "VERTEX_SE2 0 0 0 0\nVERTEX_SE2 1 1 0 0\nVERTEX_SE2 2 2 0 0\n"
            "EDGE_SE2 0 1 1 0 0 10 0 0 10 0 100\n");
  testing::CommandResult result = RunLieslam(
      "pgo " + input + " --certify --output " + dir + "/out.g2o", dir);
  EXPECT_EQ(result.exit_status, 1);
  EXPECT_EQ(result.err, input + ":3: pose 2 is not connected to pose 0 by the "
                                "edges: the certificate needs a connected "
                                "graph\n");
  EXPECT_FALSE(FileExists(dir + "/out.g2o"));
  WriteText(input, "VERTEX_SE2 0 0 0 0\nVERTEX_SE2 1 1 0 0\n"
                   "VERTEX_SE3:QUAT 2 0 0 0 0 0 0 1\n"
                   "EDGE_SE2 0 1 1 0 0 10 0 0 10 0 100\n");
  result = RunLieslam("certify " + input, dir);
  EXPECT_EQ(result.exit_status, 1);
  EXPECT_EQ(result.err, input + ":3: a 3D pose in a 2D graph\n");
  result = RunLieslam("certify " + input + " --rank=7 --max_rank=5", dir);
  EXPECT_EQ(result.exit_status, 2);
  result = RunLieslam("pgo " + input + " --certify --robust=huber", dir);
  EXPECT_EQ(result.exit_status, 2);
  EXPECT_NE(result.err.find("--certify is for the plain least-squares"),
            std::string::npos);
}

// How often `needle` occurs in `text`.
int Count(const std::string& text, const std::string& needle) {
  int count = 0;
  for (size_t at = text.find(needle); at != std::string::npos;
       at = text.find(needle, at + needle.size())) {
    ++count;
  }
  return count;
}

TEST(CertifyCommand, InformationWhosePositiveDefiniteBlocksAreAllItUses) {
  // The first edge (line 9): translation block 10 I and rotation entry 100,
  // coupled by 40, so the matrix is not positive definite; the certificate
  // uses only the blocks.
  std::string text = ExactRing(false);
  const std::string isotropic = " 10 0 0 10 0 100\n";
  text.replace(text.find(isotropic), isotropic.size(), " 10 0 40 10 0 100\n");
  const std::string dir = MakeTestDirectory();
  const std::string input = dir + "/in.g2o";
  const std::string output = dir + "/out.g2o";
  WriteText(input, text);
  const std::string warning =
      input +
      ": warning: 1 of 8 edges have an information matrix that is not "
      "positive definite (the first at line 9); their rotation and "
      "translation blocks are, which is all SE-Sync's isotropic "
      "weights use\n";
  testing::CommandResult result = RunLieslam("certify " + input, dir);
  EXPECT_EQ(result.exit_status, 0) << result.out << result.err;
  EXPECT_NE(result.out.find("certified: yes\n"), std::string::npos)
      << result.out;
  EXPECT_EQ(Count(result.out, warning), 1) << result.out;
  EXPECT_EQ(Count(result.out + result.err, "not positive definite"), 1);

  // pgo's objective needs the whole matrix, also to refine a certificate:
  // refused before any solve unless the isotropic weights are asked for.
  const std::string refused =
      input +
      ":9: information matrix is not symmetric positive definite "
      "(smallest eigenvalue -5.20797); 1 of 8 edges have such a "
      "matrix, all with positive definite rotation and translation "
      "blocks (--information=isotropic takes SE-Sync's isotropic "
      "weights from those blocks alone; --repair_information clamps "
      "their eigenvalues)\n";
  for (const std::string flags : {"", " --certify"}) {
    SCOPED_TRACE(flags);
    result = RunLieslam("pgo " + input + flags + " --output " + output, dir);
    EXPECT_EQ(result.exit_status, 1);
    EXPECT_EQ(result.err, refused);
    EXPECT_FALSE(FileExists(output));
  }
  result = RunLieslam(
      "pgo " + input + " --certify --certify_compare --information=isotropic --output " +
          output,
      dir);
  EXPECT_EQ(result.exit_status, 0) << result.out << result.err;
  EXPECT_NE(result.out.find("certified: yes\n"), std::string::npos)
      << result.out;
  EXPECT_NE(result.out.find("the same optimum"), std::string::npos);
  EXPECT_EQ(Count(result.out, warning), 1) << result.out;
  EXPECT_TRUE(FileExists(output));
}

TEST(CertifyCommand, AnisotropicInformationIsWarnedAbout) {
  const std::string dir = MakeTestDirectory();
  std::string text = ExactRing(false);
  // Translation information 100 along x, 1 along y: condition number 100.
  const std::string isotropic = " 10 0 0 10 0 100\n";
  for (size_t at = text.find(isotropic); at != std::string::npos;
       at = text.find(isotropic, at)) {
    text.replace(at, isotropic.size(), " 100 0 0 1 0 100\n");
  }
  WriteText(dir + "/in.g2o", text);
  const testing::CommandResult result = RunLieslam("certify " + dir + "/in.g2o", dir);
  EXPECT_NE(result.out.find("certify: warning: 8 of 8 edges have information "
                            "far from isotropic"),
            std::string::npos)
      << result.out;
}

}  // namespace
}  // namespace lieslam
