// lieslam pgo on bad input: each class of defect gives the one-line error
// "FILE:LINE: what is wrong" on stderr, a non-zero exit status, and no
// output file; the options that accept the defect instead are checked too.
#include <gtest/gtest.h>

#include <string>

#include "testing/command_line.h"

namespace lieslam {
namespace {

using testing::FileExists;
using testing::MakeTestDirectory;
using testing::RunLieslam;
using testing::WriteText;

constexpr const char* kInfo3 = " 1 0 0 1 0 1";
constexpr const char* kVertices =
    "VERTEX_SE2 0 0 0 0\n"
    "VERTEX_SE2 1 1 0 0\n";

struct BadInputCase {
  const char* name;
  std::string text;
  // Expected stderr after "FILE:" (the line number and the message).
  std::string message;
};

class PgoBadInputTest : public ::testing::TestWithParam<BadInputCase> {};

TEST_P(PgoBadInputTest, FailsWithFileLineMessageAndWritesNothing) {
  const BadInputCase& c = GetParam();
  const std::string dir = MakeTestDirectory();
  const std::string input = dir + "/in.g2o";
  const std::string output = dir + "/out.g2o";
  const std::string trajectory = dir + "/out.txt";
  WriteText(input, c.text);
  const testing::CommandResult result = RunLieslam(
      "pgo " + input + " --output " + output + " --trajectory " + trajectory,
      dir);
  EXPECT_NE(result.exit_status, 0);
  EXPECT_EQ(result.err, input + ":" + c.message + "\n");
  EXPECT_FALSE(FileExists(output));
  EXPECT_FALSE(FileExists(trajectory));
}

std::string Edge(int i, int j) {
  return "EDGE_SE2 " + std::to_string(i) + " " + std::to_string(j) + " 1 0 0" +
         kInfo3 + "\n";
}

INSTANTIATE_TEST_SUITE_P(
    AllClasses, PgoBadInputTest,
    ::testing::Values(
        BadInputCase{"UnknownTag",
                     std::string(kVertices) + "VERTEX_FOO 3 1\n" + Edge(0, 1),
                     "3: unknown tag 'VERTEX_FOO' (--ignore_unknown_tags "
                     "skips such lines)"},
        BadInputCase{"WrongFieldCount",
                     std::string(kVertices) + "EDGE_SE2 0 1 1 0 0 1 0 0 1 0\n",
                     "3: EDGE_SE2 needs 11 fields after the tag, found 10"},
        BadInputCase{"NonNumeric",
                     "VERTEX_SE2 0 0 0 0\nVERTEX_SE2 1 1 zero 0\n" + Edge(0, 1),
                     "2: expected a number, found 'zero'"},
        BadInputCase{"NonFinite",
                     "VERTEX_SE2 0 0 0 0\nVERTEX_SE2 1 1 nan 0\n" + Edge(0, 1),
                     "2: non-finite number 'nan'"},
        BadInputCase{
            "Infinite",
            std::string(kVertices) + "EDGE_SE2 0 1 inf 0 0" + kInfo3 + "\n",
            "3: non-finite number 'inf'"},
        BadInputCase{"QuaternionNorm",
                     "VERTEX_SE3:QUAT 0 0 0 0 0 0 0 1\n"
                     "VERTEX_SE3:QUAT 1 0 0 0 0 0 0 1.01\n",
                     "2: quaternion norm 1.01 is not within 1e-03 of 1"},
        BadInputCase{"InformationNotPositiveDefinite",
                     std::string(kVertices) + Edge(0, 1) +
                         "EDGE_SE2 0 1 1 0 0 1 2 0 1 0 1\n",
                     "4: information matrix is not symmetric positive definite "
                     "(smallest eigenvalue -1); 1 of 2 edges "
                     "have such a matrix (--repair_information clamps their "
                     "eigenvalues)"},
        BadInputCase{"InformationBlocksPositiveDefinite",
                     std::string(kVertices) + Edge(0, 1) +
                         "EDGE_SE2 0 1 1 0 0 10 0 40 10 0 100\n",
                     "4: information matrix is not symmetric positive definite "
                     "(smallest eigenvalue -5.20797); 1 of 2 edges have such a "
                     "matrix, all with positive definite rotation and "
                     "translation blocks (--information=isotropic takes "
                     "SE-Sync's isotropic weights from those blocks alone; "
                     "--repair_information clamps their eigenvalues)"},
        BadInputCase{
            "DuplicateVertex",
            std::string(kVertices) + "VERTEX_SE2 1 2 0 0\n" + Edge(0, 1),
            "3: duplicate vertex id 1 (first defined at line 2)"},
        BadInputCase{"EdgeToUnknownVertex",
                     std::string(kVertices) + Edge(0, 1) + Edge(1, 5),
                     "4: EDGE_SE2 refers to unknown vertex 5"},
        BadInputCase{"SelfLoop", std::string(kVertices) + Edge(1, 1),
                     "3: self-loop: EDGE_SE2 joins vertex 1 to itself"},
        BadInputCase{"EmptyGraph", "# nothing here\n\n",
                     " empty graph: no vertices and no edges"},
        BadInputCase{"NotConnectedToGauge",
                     std::string(kVertices) +
                         "VERTEX_SE2 2 0 1 0\nVERTEX_SE2 3 1 1 0\n" +
                         Edge(0, 1) + Edge(2, 3),
                     "3: graph is not connected to the gauge: 2 components, 1 "
                     "without a FIX vertex or prior: vertex 2 (2 vertices) "
                     "(--fix_each_component holds the lowest-id pose of each "
                     "constant)"}),
    [](const ::testing::TestParamInfo<BadInputCase>& info) {
      return std::string(info.param.name);
    });

// The options that accept a defect: the run succeeds, writes its output and
// says what it did.
struct AcceptedCase {
  const char* name;
  std::string text;
  std::string flag;
  std::string note;
};

class PgoAcceptedInputTest : public ::testing::TestWithParam<AcceptedCase> {};

TEST_P(PgoAcceptedInputTest, SucceedsAndSaysSo) {
  const AcceptedCase& c = GetParam();
  const std::string dir = MakeTestDirectory();
  const std::string input = dir + "/in.g2o";
  const std::string output = dir + "/out.g2o";
  WriteText(input, c.text);
  const testing::CommandResult result =
      RunLieslam("pgo " + input + " --output " + output + " " + c.flag, dir);
  EXPECT_EQ(result.exit_status, 0) << result.err;
  EXPECT_TRUE(FileExists(output));
  const std::string all = result.out + result.err;
  EXPECT_NE(all.find(c.note), std::string::npos) << all;
}

INSTANTIATE_TEST_SUITE_P(
    Options, PgoAcceptedInputTest,
    ::testing::Values(
        AcceptedCase{"IgnoreUnknownTags",
                     std::string(kVertices) + "VERTEX_FOO 3 1\n" + Edge(0, 1) +
                         "VERTEX_FOO 4 1\n",
                     "--ignore_unknown_tags",
                     ":3: warning: ignored 2 line(s) with unknown tag "
                     "'VERTEX_FOO'"},
        AcceptedCase{"RepairInformation",
                     std::string(kVertices) + Edge(0, 1) +
                         "EDGE_SE2 0 1 1 0 0 1 2 0 1 0 1\n",
                     "--repair_information",
                     "repaired 1 of 2 information matrices"},
        AcceptedCase{"IsotropicInformation",
                     std::string(kVertices) + Edge(0, 1) +
                         "EDGE_SE2 0 1 1 0 0 10 0 40 10 0 100\n",
                     "--information=isotropic",
                     ": warning: 1 of 2 edges have an information matrix that "
                     "is not positive definite (the first at line 4)"},
        AcceptedCase{"FixEachComponent",
                     std::string(kVertices) +
                         "VERTEX_SE2 2 0 1 0\nVERTEX_SE2 3 1 1 0\n" +
                         Edge(0, 1) + Edge(2, 3),
                     "--fix_each_component",
                     "not connected to the gauge; holding vertex 2 constant"},
        AcceptedCase{"QuaternionWithinTolerance",
                     "VERTEX_SE3:QUAT 0 0 0 0 0 0 0 1\n"
                     "VERTEX_SE3:QUAT 1 0 0 0 0 0 0 1.0009\n"
                     "EDGE_SE3:QUAT 0 1 1 0 0 0 0 0 1 1 0 0 0 0 0 1 0 0 0 0 "
                     "1 0 0 0 1 0 0 1 0 1\n",
                     "", "final cost"}),
    [](const ::testing::TestParamInfo<AcceptedCase>& info) {
      return std::string(info.param.name);
    });

}  // namespace
}  // namespace lieslam
