// The g2o reader and writer: every supported tag, irregular whitespace,
// comments, reversed and parallel edges, files without vertex lines,
// quaternion renormalization, and exact round trips (tags, ids,
// measurements, information, FIX) of fixtures and bundled files.
#include "lieslam/io/g2o.h"

#include <gtest/gtest.h>

#include <sstream>
#include <string>
#include <vector>

#include "lieslam/io/input_error.h"
#include "testing/command_line.h"
#include "testing/data_folder.h"

namespace lieslam {
namespace {

using testing::DataFile;
using testing::MakeTestDirectory;
using testing::WriteText;

// Every tag once, with tabs, double spaces, trailing spaces, a comment, a
// blank line, a reversed edge (2 -> 1) and a parallel edge (0 -> 1 twice).
constexpr const char* kAllTags =
    "# a comment line\n"
    "PARAMS_SE3OFFSET 0 0 0 0 0 0 0 1\n"
    "PARAMS_SE3OFFSET 1 0.1 0.2 0.3 0 0 0.7071067811865476 0.7071067811865476\n"
    "VERTEX_SE3:QUAT 0 0 0 0 0 0 0 1\n"
    "VERTEX_SE3:QUAT\t1  1 0 0  0 0 0 1   \n"
    "\n"
    "VERTEX_SE3:QUAT 2 2 0 0 0 0 0.0998334166 0.9950041653  # yaw 0.2\n"
    "VERTEX_TRACKXYZ 3 1 1 1\n"
    "VERTEX_SE2 10 0 0 0\n"
    "VERTEX_SE2 11 1 0 0.1\n"
    "VERTEX_XY 12 1 1\n"
    "FIX 0 10\n"
    "EDGE_SE3:QUAT 0 1 1 0 0 0 0 0 1 1 0 0 0 0 0 1 0 0 0 0 1 0 0 0 4 0 0 4 0 "
    "4\n"
    "EDGE_SE3:QUAT 0 1 1.1 0 0 0 0 0 1 1 0.1 0 0 0 0 1 0 0 0 0 1 0 0 0 4 0 0 "
    "4 0 4\n"
    "EDGE_SE3:QUAT 2 1 -1 0 0 0 0 -0.0998334166 0.9950041653 1 0 0 0 0 0 1 0 0 "
    "0 0 1 0 0 0 4 0 0 4 0 4\n"
    "EDGE_SE3_PRIOR 0 1 0.1 0.2 0.3 0 0 0.7071067811865476 0.7071067811865476 "
    "1 0 0 0 0 0 1 0 0 0 0 1 0 0 0 4 0 0 4 0 4\n"
    "EDGE_SE3_TRACKXYZ 1 3 1 0.5 0.5 0.5 1 0.2 0 1 0 1\n"
    "EDGE_SE2 11 10 -1 0 -0.1 1 0 0 1 0 10\n"
    "EDGE_PRIOR_SE2 10 0 0 0 1 0 0 1 0 10\n"
    "EDGE_SE2_XY 11 12 0 1 2 0.5 2\n";

G2oGraph Read(const std::string& text, const G2oReadOptions& options = {}) {
  const std::string path = MakeTestDirectory() + "/graph.g2o";
  WriteText(path, text);
  std::vector<std::string> warnings;
  return ReadG2o(path, options, &warnings);
}

G2oGraph ReadBack(const G2oGraph& graph) {
  std::ostringstream out;
  WriteG2o(graph, out);
  return Read(out.str());
}

// Exact equality: %.17g round-trips every double.
void ExpectSameGraph(const G2oGraph& a, const G2oGraph& b) {
  ASSERT_EQ(a.offsets.size(), b.offsets.size());
  for (size_t k = 0; k < a.offsets.size(); ++k) {
    EXPECT_EQ(a.offsets[k].id, b.offsets[k].id);
    EXPECT_EQ(a.offsets[k].offset, b.offsets[k].offset);
  }
  ASSERT_EQ(a.vertices.size(), b.vertices.size());
  for (size_t k = 0; k < a.vertices.size(); ++k) {
    EXPECT_EQ(a.vertices[k].type, b.vertices[k].type);
    EXPECT_EQ(a.vertices[k].id, b.vertices[k].id);
    EXPECT_EQ(a.vertices[k].estimate, b.vertices[k].estimate) << "vertex " << k;
  }
  EXPECT_EQ(a.fixed, b.fixed);
  ASSERT_EQ(a.edges.size(), b.edges.size());
  for (size_t k = 0; k < a.edges.size(); ++k) {
    EXPECT_EQ(a.edges[k].type, b.edges[k].type);
    EXPECT_EQ(a.edges[k].vertices, b.edges[k].vertices);
    EXPECT_EQ(a.edges[k].offset_id, b.edges[k].offset_id);
    EXPECT_EQ(a.edges[k].measurement, b.edges[k].measurement) << "edge " << k;
    EXPECT_EQ(a.edges[k].information, b.edges[k].information) << "edge " << k;
  }
}

TEST(G2oReader, ReadsEveryTag) {
  const G2oGraph graph = Read(kAllTags);
  EXPECT_TRUE(graph.has_vertex_lines);
  ASSERT_EQ(graph.offsets.size(), 2u);
  ASSERT_EQ(graph.vertices.size(), 7u);
  EXPECT_EQ(graph.vertices[1].type, G2oVertexType::kSE3Quat);
  EXPECT_EQ(graph.vertices[1].estimate(0), 1.0);
  EXPECT_EQ(graph.vertices[3].type, G2oVertexType::kTrackXYZ);
  EXPECT_EQ(graph.vertices[6].type, G2oVertexType::kXY);
  EXPECT_EQ(graph.fixed, (std::vector<int>{0, 10}));
  ASSERT_EQ(graph.edges.size(), 8u);
  EXPECT_EQ(graph.edges[2].vertices, (std::vector<int>{2, 1}));
  EXPECT_EQ(graph.edges[3].type, G2oEdgeType::kSE3Prior);
  EXPECT_EQ(graph.edges[3].offset_id, 1);
  EXPECT_EQ(graph.edges[4].type, G2oEdgeType::kSE3TrackXYZ);
  EXPECT_EQ(graph.edges[4].offset_id, 1);
  // Upper triangle row-major: 1 0.2 0 / 1 0 / 1 for EDGE_SE3_TRACKXYZ.
  EXPECT_EQ(graph.edges[4].information(0, 1), 0.2);
  EXPECT_EQ(graph.edges[4].information(1, 0), 0.2);
  EXPECT_EQ(graph.edges[1].information(0, 1), 0.1);
  EXPECT_EQ(graph.edges[1].information(5, 5), 4.0);
  EXPECT_EQ(graph.edges[6].type, G2oEdgeType::kPriorSE2);
  EXPECT_EQ(graph.edges[6].vertices, (std::vector<int>{10}));
  EXPECT_EQ(graph.edges[7].information(0, 1), 0.5);
}

TEST(G2oReader, RenormalizesQuaternionsWithinTolerance) {
  // Norm 1 + 5e-4: within 1e-3, renormalized silently.
  const G2oGraph graph = Read(
      "VERTEX_SE3:QUAT 0 0 0 0 0 0 0 1.0005\n"
      "VERTEX_SE3:QUAT 1 0 0 0 0 0 0 1\n"
      "EDGE_SE3:QUAT 0 1 0 0 0 0 0 0 0.9995 1 0 0 0 0 0 1 0 0 0 0 1 0 0 0 1 "
      "0 0 1 0 1\n");
  EXPECT_EQ(graph.vertices[0].estimate(6), 1.0);
  EXPECT_EQ(graph.edges[0].measurement(6), 1.0);
}

TEST(G2oReader, CreatesVerticesNamedOnlyByEdges) {
  const G2oGraph graph = Read(
      "EDGE_SE2 0 1 1 0 0 1 0 0 1 0 1\n"
      "EDGE_SE2 2 1 1 0 0 1 0 0 1 0 1\n"
      "EDGE_SE2_XY 2 7 1 0 1 0 1\n");
  EXPECT_FALSE(graph.has_vertex_lines);
  ASSERT_EQ(graph.vertices.size(), 4u);
  EXPECT_EQ(graph.vertices[0].id, 0);
  EXPECT_EQ(graph.vertices[2].id, 2);
  EXPECT_EQ(graph.vertices[3].id, 7);
  EXPECT_EQ(graph.vertices[3].type, G2oVertexType::kXY);
}

TEST(G2oReader, ReportsFileAndLine) {
  try {
    Read("VERTEX_SE2 0 0 0 0\n\n# comment\nVERTEX_SE2 1 0 0\n");
    FAIL() << "no error";
  } catch (const InputError& error) {
    EXPECT_EQ(error.line(), 4);
    EXPECT_NE(std::string(error.what())
                  .find("/graph.g2o:4: VERTEX_SE2 needs 4 "
                        "fields after the tag, found 3"),
              std::string::npos)
        << error.what();
  }
}

// Two 3D poses: an edge with identity information (line 3), one whose
// rotation and translation blocks are 100 I but coupled by 150 I, so that
// the matrix has eigenvalues 250 and -50 (line 4), and `extra`.
std::string CoupledEdges(const std::string& extra = "") {
  return "VERTEX_SE3:QUAT 0 0 0 0 0 0 0 1\n"
         "VERTEX_SE3:QUAT 1 1 0 0 0 0 0 1\n"
         "EDGE_SE3:QUAT 0 1 1 0 0 0 0 0 1 "
         "1 0 0 0 0 0 1 0 0 0 0 1 0 0 0 1 0 0 1 0 1\n"
         "EDGE_SE3:QUAT 0 1 1 0 0 0 0 0 1 "
         "100 0 0 150 0 0 100 0 0 150 0 100 0 0 150 100 0 0 100 0 100\n" +
         extra;
}

// What the reader makes of `text` under `options`: the error, or the
// warnings.
std::string ReadOutcome(const std::string& text, const G2oReadOptions& options,
                        G2oGraph* graph = nullptr) {
  std::istringstream in(text);
  std::vector<std::string> warnings;
  try {
    const G2oGraph read = ReadG2o(in, "graph.g2o", options, &warnings);
    if (graph != nullptr) *graph = read;
  } catch (const InputError& error) {
    return std::string("error: ") + error.what();
  }
  std::string joined;
  for (const std::string& warning : warnings) joined += warning + "\n";
  return joined;
}

TEST(G2oReader, AcceptsInformationWithPositiveDefiniteBlocksOnRequest) {
  const std::string refused =
      "error: graph.g2o:4: information matrix is not symmetric positive "
      "definite (smallest eigenvalue -50); 1 of 2 edges have such a matrix, "
      "all with positive definite rotation and translation blocks "
      "(--information=isotropic takes SE-Sync's isotropic weights from those "
      "blocks alone; --repair_information clamps their eigenvalues)";
  EXPECT_EQ(ReadOutcome(CoupledEdges(), {}), refused);

  G2oReadOptions accept;
  accept.accept_block_positive_definite = true;
  G2oGraph graph;
  EXPECT_EQ(ReadOutcome(CoupledEdges(), accept, &graph),
            "graph.g2o: warning: 1 of 2 edges have an information matrix that "
            "is not positive definite (the first at line 4); their rotation "
            "and translation blocks are, which is all SE-Sync's isotropic "
            "weights use\n");
  EXPECT_EQ(graph.edges[1].information(0, 3), 150.0);  // kept as written
  // Where the whole matrix is used, the graph is refused as by default.
  try {
    RequirePositiveDefiniteInformation(graph);
    ADD_FAILURE() << "no error";
  } catch (const InputError& error) {
    EXPECT_EQ(std::string("error: ") + error.what(), refused);
  }

  // 2D: translation block 10 I, rotation entry 100, coupled by 40.
  EXPECT_NE(ReadOutcome("VERTEX_SE2 0 0 0 0\nVERTEX_SE2 1 1 0 0\n"
                        "EDGE_SE2 0 1 1 0 0 10 0 40 10 0 100\n",
                        accept)
                .find("warning: 1 of 1 edges have an information matrix"),
            std::string::npos);
}

TEST(G2oReader, RefusesOrRepairsInformationWithABadBlock) {
  // Line 5: translation block diag(1, -1, 1).
  const std::string bad_block =
      "EDGE_SE3:QUAT 0 1 1 0 0 0 0 0 1 "
      "1 0 0 0 0 0 -1 0 0 0 0 1 0 0 0 1 0 0 1 0 1\n";
  G2oReadOptions accept;
  accept.accept_block_positive_definite = true;
  EXPECT_EQ(ReadOutcome(CoupledEdges(bad_block), accept),
            "error: graph.g2o:5: information matrix is not symmetric positive "
            "definite (smallest eigenvalue -1); 1 of 3 edges have such a "
            "matrix without positive definite rotation and translation blocks "
            "(--repair_information clamps their eigenvalues)");
  // Without acceptance the message offers the isotropic weights only when
  // they would take every refused matrix; here one has a bad block.
  EXPECT_EQ(ReadOutcome(CoupledEdges(bad_block), {}),
            "error: graph.g2o:4: information matrix is not symmetric positive "
            "definite (smallest eigenvalue -50); 2 of 3 edges have such a "
            "matrix (--repair_information clamps their eigenvalues)");
  // Repair, asked for, takes every such matrix.
  G2oReadOptions both = accept;
  both.repair_information = true;
  EXPECT_EQ(ReadOutcome(CoupledEdges(bad_block), both),
            "graph.g2o: repaired 2 of 3 information matrices that were not "
            "positive definite (eigenvalues clamped to 1e-9 of the largest)\n");
}

TEST(G2oWriter, RoundTripsEveryTag) {
  const G2oGraph graph = Read(kAllTags);
  ExpectSameGraph(graph, ReadBack(graph));
}

// Files of the benchmark data folder; skipped unless all three are there.
TEST(G2oWriter, RoundTripsBundledFiles) {
  const std::vector<std::string> names = {"tinyGrid3D", "MIT", "smallGrid3D"};
  for (const std::string& name : names) {
    LIESLAM_SKIP_WITHOUT_DATA("g2o/" + name + ".g2o");
  }
  for (const std::string& name : names) {
    SCOPED_TRACE(name);
    std::vector<std::string> warnings;
    const G2oGraph graph =
        ReadG2o(DataFile("g2o/" + name + ".g2o"), {}, &warnings);
    ExpectSameGraph(graph, ReadBack(graph));
  }
}

}  // namespace
}  // namespace lieslam
