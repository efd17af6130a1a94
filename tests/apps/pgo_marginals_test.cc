// lieslam pgo --marginals on the bundled graphs: the CSV's layout (one row
// per vertex, the upper triangle under named columns, held vertices exact),
// the two frames (the physical axes of the right perturbation only rotate
// the position block), the perturbation-free physical axes, and the flags
// refused in words.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "testing/command_line.h"

namespace lieslam {
namespace {

using testing::MakeTestDirectory;
using testing::RunLieslam;

struct Row {
  int id = 0;
  std::string tag;
  int dimension = 0;
  bool held = false;
  std::vector<std::string> fields;  // the c_r_c columns, empty where unused
};

struct MarginalsCsv {
  std::string comment;
  std::vector<std::string> header;
  std::vector<Row> rows;
  // Entry (r, c) of a row's covariance, either triangle.
  double At(const Row& row, int r, int c) const {
    if (r > c) std::swap(r, c);
    const std::string name = "c_" + std::to_string(r) + "_" + std::to_string(c);
    for (size_t k = 4; k < header.size(); ++k) {
      if (header[k] == name) return std::stod(row.fields[k - 4]);
    }
    ADD_FAILURE() << "no column " << name;
    return NAN;
  }
};

std::vector<std::string> Split(const std::string& line) {
  std::vector<std::string> fields;
  std::stringstream stream(line);
  std::string field;
  while (std::getline(stream, field, ',')) fields.push_back(field);
  if (!line.empty() && line.back() == ',') fields.emplace_back();
  return fields;
}

MarginalsCsv ReadMarginals(const std::string& path) {
  std::ifstream in(path);
  MarginalsCsv csv;
  std::string line;
  std::getline(in, csv.comment);
  std::getline(in, line);
  csv.header = Split(line);
  while (std::getline(in, line)) {
    const std::vector<std::string> f = Split(line);
    EXPECT_EQ(f.size(), csv.header.size()) << line;
    Row row;
    row.id = std::stoi(f.at(0));
    row.tag = f.at(1);
    row.dimension = std::stoi(f.at(2));
    row.held = f.at(3) == "1";
    row.fields.assign(f.begin() + 4, f.end());
    csv.rows.push_back(row);
  }
  return csv;
}

MarginalsCsv Pgo(const std::string& file, const std::string& flags) {
  const std::string dir = MakeTestDirectory();
  const testing::CommandResult result = RunLieslam(
      "pgo " + file + " --marginals=" + dir + "/m.csv " + flags, dir);
  EXPECT_EQ(result.exit_status, 0) << result.out << result.err;
  EXPECT_NE(result.out.find("marginal covariance of"), std::string::npos);
  return ReadMarginals(dir + "/m.csv");
}

TEST(PgoMarginals, OneRowPerVertexWithTheGaugeExactAndSmallerVerticesPadded) {
  const MarginalsCsv csv = Pgo("data/g2o/all-tags.g2o", "");
  EXPECT_NE(csv.comment.find("tangent of the right perturbation"),
            std::string::npos);
  // The largest vertex is a 3D pose: 21 entries of the upper triangle.
  ASSERT_EQ(csv.header.size(), 4u + 21u);
  EXPECT_EQ(csv.header[4], "c_0_0");
  EXPECT_EQ(csv.header.back(), "c_5_5");
  bool saw_point = false;
  for (const Row& row : csv.rows) {
    for (int r = 0; r < row.dimension; ++r) {
      for (int c = r; c < row.dimension; ++c) {
        const double value = csv.At(row, r, c);
        EXPECT_TRUE(std::isfinite(value));
        if (row.held) {
          EXPECT_EQ(value, 0.0);
        } else if (r == c) {
          EXPECT_GT(value, 0.0);
        }
      }
    }
    if (row.tag == "VERTEX_XY") {
      saw_point = true;
      EXPECT_EQ(row.dimension, 2);
      EXPECT_TRUE(row.fields[2].empty()) << "c_0_2 of a 2D point";
    }
  }
  EXPECT_TRUE(saw_point);
}

// Right perturbation in 2D: the physical axes are the tangent's with the
// position rotated into the world, so the heading variance and the trace of
// the position block are the same in both frames.
TEST(PgoMarginals, PhysicalAxesOfTheRightPerturbationRotateThePositionOnly) {
  const MarginalsCsv tangent = Pgo("data/g2o/intel-cut.g2o", "");
  const MarginalsCsv physical =
      Pgo("data/g2o/intel-cut.g2o", "--marginals_frame=physical");
  ASSERT_EQ(tangent.rows.size(), 8u);
  ASSERT_EQ(physical.rows.size(), 8u);
  EXPECT_TRUE(tangent.rows[0].held);
  for (size_t i = 1; i < tangent.rows.size(); ++i) {
    const Row& t = tangent.rows[i];
    const Row& p = physical.rows[i];
    const double scale = tangent.At(t, 1, 1) + tangent.At(t, 2, 2);
    // Rotating a 2x2 block by a unit-norm rotation: rounding only.
    EXPECT_NEAR(tangent.At(t, 0, 0), physical.At(p, 0, 0),
                1e-14 * tangent.At(t, 0, 0));
    EXPECT_NEAR(scale, physical.At(p, 1, 1) + physical.At(p, 2, 2),
                1e-14 * scale);
  }
}

// Both perturbations describe the same posterior; in the physical axes the
// covariances agree to first order, and on a chain (no loop closures: zero
// residuals at the solution) the linearized models coincide, so they agree
// to rounding (measured 3e-15 of the block's largest entry).
TEST(PgoMarginals, PhysicalAxesDoNotDependOnThePerturbation) {
  for (const std::string file :
       {"data/g2o/sphere2500-cut.g2o", "data/g2o/intel-cut.g2o"}) {
    const MarginalsCsv left =
        Pgo(file, "--perturbation=left --marginals_frame=physical");
    const MarginalsCsv right =
        Pgo(file, "--perturbation=right --marginals_frame=physical");
    ASSERT_EQ(left.rows.size(), right.rows.size());
    for (size_t i = 0; i < left.rows.size(); ++i) {
      const Row& l = left.rows[i];
      const Row& r = right.rows[i];
      double scale = 0;
      for (int a = 0; a < r.dimension; ++a) {
        scale = std::max(scale, right.At(r, a, a));
      }
      for (int a = 0; a < r.dimension; ++a) {
        for (int b = a; b < r.dimension; ++b) {
          EXPECT_NEAR(left.At(l, a, b), right.At(r, a, b), 1e-12 * scale)
              << file << " vertex " << r.id << " entry " << a << "," << b;
        }
      }
    }
  }
}

TEST(PgoMarginals, RefusesAnUnknownFrameAndAFrameWithoutAFile) {
  const std::string dir = MakeTestDirectory();
  testing::CommandResult result =
      RunLieslam("pgo data/g2o/intel-cut.g2o --marginals=" + dir +
                     "/m.csv --marginals_frame=world",
                 dir);
  EXPECT_EQ(result.exit_status, 2);
  EXPECT_NE(result.err.find("--marginals_frame=world: expected tangent | physical"),
            std::string::npos)
      << result.err;
  result = RunLieslam(
      "pgo data/g2o/intel-cut.g2o --marginals_frame=physical", dir);
  EXPECT_EQ(result.exit_status, 2);
  EXPECT_NE(result.err.find("--marginals_frame needs --marginals=FILE"),
            std::string::npos)
      << result.err;
  EXPECT_FALSE(std::ifstream(dir + "/m.csv").good());
}

}  // namespace
}  // namespace lieslam
