// Chordal initialization (lieslam/pgo/chordal_initialization.h) on synthetic
// graphs: with exact measurements it recovers the poses up to the gauge (2D
// and 3D, with loops, reversed edges, anisotropic information, priors as the
// gauge and landmarks); with noisy measurements it starts the solver in the
// basin of the optimum reached from the truth.
#include "lieslam/pgo/chordal_initialization.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include <cmath>
#include <string>
#include <utility>
#include <vector>

#include "lieslam/io/g2o_lie.h"
#include "lieslam/pgo/pose_graph.h"

namespace lieslam {
namespace {

constexpr int kNumPoses = 12;

// Exact measurements make the true rotations (and then translations) zero
// every residual of the two positive definite least-squares problems, so
// they are their unique minimizers; what is left is rounding, amplified by
// the conditioning of these 12-pose systems (information eigenvalues within
// a factor of about 100): observed below 1e-12, bounded here by 1e-9.
constexpr double kExactTolerance = 1e-9;

// Deterministic "random" numbers in [-1, 1].
double Wiggle(int k, int salt) { return std::sin(1.7 * k + 0.9 * salt + 0.3); }

SE3d TruePose3(int k) {
  SE3d::Tangent xi;
  xi << 1.2 * Wiggle(k, 0), 0.9 * Wiggle(k, 1), 1.5 * Wiggle(k, 2),
      3.0 * Wiggle(k, 3), 2.0 * Wiggle(k, 4), 0.5 * k;
  return SE3d::Exp(xi);
}

SE2d TruePose2(int k) {
  return SE2d(2.5 * Wiggle(k, 5), Eigen::Vector2d(3.0 * Wiggle(k, 6), 0.4 * k));
}

// A symmetric positive definite matrix that differs per edge, with
// eigenvalues between 1 and about 100.
Eigen::MatrixXd Information(int size, int edge) {
  Eigen::MatrixXd m(size, size);
  for (int r = 0; r < size; ++r) {
    for (int c = 0; c < size; ++c) m(r, c) = 2.0 * Wiggle(r + 3 * c, edge);
  }
  return m * m.transpose() + Eigen::MatrixXd::Identity(size, size);
}

// Odometry i -> i+1, loops i -> i+3 and reversed loops i+4 -> i.
std::vector<std::pair<int, int>> EdgeList() {
  std::vector<std::pair<int, int>> edges;
  for (int i = 0; i + 1 < kNumPoses; ++i) edges.emplace_back(i, i + 1);
  for (int i = 0; i + 3 < kNumPoses; i += 2) edges.emplace_back(i, i + 3);
  for (int i = 0; i + 4 < kNumPoses; i += 3) edges.emplace_back(i + 4, i);
  return edges;
}

// Vertex estimates far from the truth (the file's "guess").
Eigen::VectorXd BadGuess3(int k) {
  return G2oFromSE3(
      SE3d::Exp((SE3d::Tangent() << 2, -1, 0.5, 10, k, -3).finished()));
}

G2oEdge Edge(G2oEdgeType type, std::vector<int> vertices,
             Eigen::VectorXd measurement, Eigen::MatrixXd information,
             int line) {
  G2oEdge e;
  e.type = type;
  e.vertices = std::move(vertices);
  e.measurement = std::move(measurement);
  e.information = std::move(information);
  e.line = line;
  return e;
}

// noise: size of the deterministic error applied to each measurement
// (rotation in rad, translation in m).
G2oGraph Graph3(double noise) {
  G2oGraph graph;
  graph.path = "synthetic3d";
  graph.has_vertex_lines = true;
  for (int k = 0; k < kNumPoses; ++k) {
    graph.vertices.push_back({G2oVertexType::kSE3Quat, k, BadGuess3(k), k + 1});
  }
  int line = kNumPoses;
  for (const auto& [i, j] : EdgeList()) {
    ++line;
    SE3d::Tangent error;
    for (int c = 0; c < 6; ++c) error(c) = noise * Wiggle(line, c);
    const SE3d z = TruePose3(i).Inverse() * TruePose3(j) * SE3d::Exp(error);
    graph.edges.push_back(Edge(G2oEdgeType::kSE3Quat, {i, j}, G2oFromSE3(z),
                               Information(6, line), line));
  }
  return graph;
}

G2oGraph Graph2() {
  G2oGraph graph;
  graph.path = "synthetic2d";
  graph.has_vertex_lines = true;
  for (int k = 0; k < kNumPoses; ++k) {
    graph.vertices.push_back({G2oVertexType::kSE2, k,
                              Eigen::Vector3d(5.0, -k, 3.0 - 0.5 * k), k + 1});
  }
  int line = kNumPoses;
  for (const auto& [i, j] : EdgeList()) {
    ++line;
    const SE2d z = TruePose2(i).Inverse() * TruePose2(j);
    graph.edges.push_back(Edge(G2oEdgeType::kSE2, {i, j}, G2oFromSE2(z),
                               Information(3, line), line));
  }
  return graph;
}

// |Log(expected^{-1} actual)|, rotation and translation parts together.
double Distance(const SE3d& expected, const SE3d& actual) {
  return (expected.Inverse() * actual).Log().norm();
}
double Distance(const SE2d& expected, const SE2d& actual) {
  return (expected.Inverse() * actual).Log().norm();
}

std::vector<bool> HoldFirst(const G2oGraph& graph) {
  std::vector<bool> constant(graph.vertices.size(), false);
  constant[0] = true;
  return constant;
}

// The gauge pose 0 keeps its (wrong) estimate G; every other pose becomes
// G T_0^{-1} T_k exactly: the truth up to the gauge.
// The nearest rotation of a scaled, perturbed rotation is that rotation when
// the perturbation is symmetric (it only stretches); a reflection maps to
// the nearest proper rotation; in 2D the angle of the rotation part.
TEST(NearestRotation, ProjectsOntoSO2AndSO3) {
  const Eigen::Matrix3d r =
      Eigen::AngleAxisd(2.9, Eigen::Vector3d(1, -2, 0.5).normalized())
          .toRotationMatrix();
  Eigen::Matrix3d stretch;
  stretch << 1.3, 0.1, -0.2, 0.1, 0.8, 0.05, -0.2, 0.05, 1.1;
  // Closed form within a few ulps of SVD round-off.
  EXPECT_LT((NearestRotation(r * stretch) - r).norm(), 1e-12);
  const Eigen::Matrix3d reflected = r * Eigen::Vector3d(1, 1, -1).asDiagonal();
  const Eigen::Matrix3d proper = NearestRotation(reflected);
  EXPECT_NEAR(proper.determinant(), 1.0, 1e-12);
  EXPECT_LT((proper.transpose() * proper - Eigen::Matrix3d::Identity()).norm(),
            1e-12);

  const Eigen::Matrix2d r2 = Eigen::Rotation2Dd(-2.5).toRotationMatrix();
  Eigen::Matrix2d symmetric_traceless;
  symmetric_traceless << 0.3, 0.2, 0.2, -0.3;
  const Eigen::Matrix3d planar = NearestRotation(1.7 * r2 + symmetric_traceless);
  EXPECT_LT((planar.topLeftCorner<2, 2>() - r2).norm(), 1e-12);
  EXPECT_EQ(planar(2, 2), 1.0);
}

TEST(ChordalInitialization, Exact3dRecoversPosesUpToTheGauge) {
  G2oGraph graph = Graph3(0.0);
  const SE3d gauge = SE3FromG2o(graph.vertices[0].estimate);
  std::vector<std::string> notes;
  InitializeChordal(HoldFirst(graph), InformationSemantics::kG2o, &graph,
                    &notes);
  EXPECT_TRUE(notes.empty());
  EXPECT_EQ(SE3FromG2o(graph.vertices[0].estimate).quaternion().coeffs(),
            gauge.quaternion().coeffs());
  for (int k = 1; k < kNumPoses; ++k) {
    const SE3d expected = gauge * TruePose3(0).Inverse() * TruePose3(k);
    EXPECT_LT(Distance(expected, SE3FromG2o(graph.vertices[k].estimate)),
              kExactTolerance)
        << "pose " << k;
  }
}

TEST(ChordalInitialization, Exact2dRecoversPosesUpToTheGauge) {
  G2oGraph graph = Graph2();
  const SE2d gauge = SE2FromG2o(graph.vertices[0].estimate);
  std::vector<std::string> notes;
  InitializeChordal(HoldFirst(graph), InformationSemantics::kG2o, &graph,
                    &notes);
  for (int k = 1; k < kNumPoses; ++k) {
    const SE2d expected = gauge * TruePose2(0).Inverse() * TruePose2(k);
    EXPECT_LT(Distance(expected, SE2FromG2o(graph.vertices[k].estimate)),
              kExactTolerance)
        << "pose " << k;
  }
}

// No constant pose: an exact prior on pose 5 is the gauge, so the poses come
// out absolute; landmarks go where their first observation puts them.
TEST(ChordalInitialization, PriorIsTheGaugeAndLandmarksFollow) {
  G2oGraph graph = Graph3(0.0);
  graph.edges.push_back(Edge(G2oEdgeType::kSE3Prior, {5},
                             G2oFromSE3(TruePose3(5)), Information(6, 99),
                             100));
  const Eigen::Vector3d landmark(1.0, -2.0, 4.0);
  graph.vertices.push_back(
      {G2oVertexType::kTrackXYZ, 50, Eigen::Vector3d::Zero(), 101});
  for (const int pose : {7, 2}) {
    graph.edges.push_back(Edge(G2oEdgeType::kSE3TrackXYZ, {pose, 50},
                               TruePose3(pose).Inverse().Act(landmark),
                               Information(3, pose), 102 + pose));
  }
  std::vector<std::string> notes;
  InitializeChordal(std::vector<bool>(graph.vertices.size(), false),
                    InformationSemantics::kG2o, &graph, &notes);
  for (int k = 0; k < kNumPoses; ++k) {
    EXPECT_LT(Distance(TruePose3(k), SE3FromG2o(graph.vertices[k].estimate)),
              kExactTolerance)
        << "pose " << k;
  }
  EXPECT_LT((graph.vertices.back().estimate - landmark).norm(),
            kExactTolerance);
}

// Two pose sets linked only through a landmark: the set without the gauge
// holds its lowest-id pose (with a note) and is placed relative to it.
TEST(ChordalInitialization, PosesLinkedOnlyByLandmarksHoldTheirLowestPose) {
  G2oGraph graph = Graph2();
  // Remove every edge between poses 0..5 and 6..11, then link the halves by
  // a landmark seen from poses 2 and 8.
  std::vector<G2oEdge> kept;
  for (const G2oEdge& e : graph.edges) {
    if ((e.vertices[0] < 6) == (e.vertices[1] < 6)) kept.push_back(e);
  }
  graph.edges = kept;
  const Eigen::Vector2d landmark(0.5, 7.0);
  graph.vertices.push_back(
      {G2oVertexType::kXY, 30, Eigen::Vector2d::Zero(), 200});
  for (const int pose : {2, 8}) {
    graph.edges.push_back(Edge(G2oEdgeType::kSE2XY, {pose, 30},
                               TruePose2(pose).Inverse().Act(landmark),
                               Information(2, pose), 201 + pose));
  }
  const SE2d held = SE2FromG2o(graph.vertices[6].estimate);
  std::vector<std::string> notes;
  InitializeChordal(HoldFirst(graph), InformationSemantics::kG2o, &graph,
                    &notes);
  ASSERT_EQ(notes.size(), 1u);
  EXPECT_NE(notes[0].find("pose 6 is linked to the gauge only through "
                          "landmarks"),
            std::string::npos)
      << notes[0];
  for (int k = 7; k < kNumPoses; ++k) {
    const SE2d expected = held * TruePose2(6).Inverse() * TruePose2(k);
    EXPECT_LT(Distance(expected, SE2FromG2o(graph.vertices[k].estimate)),
              kExactTolerance)
        << "pose " << k;
  }
}

// Noisy measurements (0.05 rad and 0.05 m per component): chordal lands
// near the truth, and the solve from it reaches the optimum of the solve
// started from the truth.
TEST(ChordalInitialization, NoisyGraphStartsInTheBasinOfTheOptimum) {
  const double noise = 0.05;
  G2oGraph graph = Graph3(noise);
  G2oGraph from_truth = graph;
  for (int k = 0; k < kNumPoses; ++k) {
    from_truth.vertices[k].estimate = G2oFromSE3(TruePose3(k));
  }
  graph.vertices[0].estimate = from_truth.vertices[0].estimate;
  PoseGraphOptions options;
  options.initialization = InitStrategy::kChordal;
  options.solve.max_iterations = 0;
  PoseGraph chordal_start(graph, options);
  for (int k = 1; k < kNumPoses; ++k) {
    // Each measurement errs by about noise * sqrt(6) = 0.12, and the errors
    // of a pose several edges from the gauge add up (observed at most 0.34
    // here); 10 noise = 0.5 bounds that, while the file guess is off by
    // more than 10.
    EXPECT_LT(Distance(TruePose3(k),
                       SE3FromG2o(chordal_start.graph().vertices[k].estimate)),
              10 * noise)
        << "pose " << k;
  }
  options.solve.max_iterations = 100;
  PoseGraph chordal(graph, options);
  options.initialization = InitStrategy::kFile;
  PoseGraph truth(from_truth, options);
  const double chordal_cost = chordal.Optimize().solve.final_cost;
  const double truth_cost = truth.Optimize().solve.final_cost;
  // Both stop at the solver's tolerances (1e-10 relative cost change; the
  // costs are then within about that of the minimum).
  EXPECT_NEAR(chordal_cost, truth_cost, 1e-9 * truth_cost);
}

}  // namespace
}  // namespace lieslam
