#include "lieslam/pgo/corrupt.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <ostream>
#include <random>
#include <stdexcept>

#include "lieslam/io/atomic_file.h"
#include "lieslam/io/g2o_lie.h"
#include "lieslam/io/input_error.h"
#include "lieslam/pgo/pose_graph.h"

namespace lieslam {
namespace {

// The position of every pose vertex (file's estimates, or chordal ones for a
// file without vertex lines, each component held at its lowest-id pose),
// by id.
std::map<int, Eigen::Vector3d> PosePositions(const G2oGraph& graph) {
  G2oGraph estimated = graph;
  if (!graph.has_vertex_lines) {
    PoseGraphOptions options;
    options.initialization = InitStrategy::kChordal;
    options.fix_each_component = true;
    estimated = PoseGraph(graph, options).graph();
  }
  std::map<int, Eigen::Vector3d> positions;
  for (const G2oVertex& v : estimated.vertices) {
    if (v.type == G2oVertexType::kSE2) {
      positions[v.id] = Eigen::Vector3d(v.estimate(0), v.estimate(1), 0.0);
    } else if (v.type == G2oVertexType::kSE3Quat) {
      positions[v.id] = v.estimate.head<3>();
    }
  }
  return positions;
}

// The extent of the positions of `ids` along each axis.
Eigen::Vector3d Extent(const std::vector<int>& ids,
                       const std::map<int, Eigen::Vector3d>& positions) {
  Eigen::Vector3d low = Eigen::Vector3d::Zero(), high = low;
  bool first = true;
  for (int id : ids) {
    const Eigen::Vector3d& p = positions.at(id);
    low = first ? p : low.cwiseMin(p);
    high = first ? p : high.cwiseMax(p);
    first = false;
  }
  return high - low;
}

// Whether two distinct, non-consecutive ids can be drawn from `ids`: any
// three distinct ids hold such a pair; two must not be consecutive.
bool HasNonConsecutivePair(const std::vector<int>& ids) {
  return ids.size() >= 3 ||
         (ids.size() == 2 && std::abs(static_cast<long>(ids[0]) - ids[1]) != 1);
}

// A relative pose of the edge's kind with a uniform rotation and a
// translation uniform within +-extent, in g2o's measurement layout.
Eigen::VectorXd RandomRelativePose(G2oEdgeType type,
                                   const Eigen::Vector3d& extent,
                                   std::mt19937_64& rng) {
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  Eigen::Vector3d t;
  for (int k = 0; k < 3; ++k) t(k) = extent(k) * unit(rng);
  if (type == G2oEdgeType::kSE2) {
    Eigen::VectorXd m(3);
    m << t(0), t(1), M_PI * unit(rng);
    return m;
  }
  std::normal_distribution<double> normal(0.0, 1.0);
  Eigen::Vector4d q;
  do {
    for (int k = 0; k < 4; ++k) q(k) = normal(rng);
  } while (q.norm() < 1e-9);
  q.normalize();
  Eigen::VectorXd m(7);
  m << t, q;
  return m;
}

}  // namespace

CorruptionMode ParseCorruptionMode(const std::string& name) {
  if (name == "add") return CorruptionMode::kAdd;
  if (name == "replace") return CorruptionMode::kReplace;
  throw std::invalid_argument("--mode must be add or replace, got '" + name +
                              "'");
}

const char* CorruptionModeName(CorruptionMode mode) {
  return mode == CorruptionMode::kAdd ? "add" : "replace";
}

void CheckOutlierFraction(double fraction) {
  if (!(fraction >= 0.0 && fraction < 1.0)) {
    char text[64];
    std::snprintf(text, sizeof(text), "%g", fraction);
    throw std::invalid_argument(
        std::string("--outliers must be a fraction of the loop closures in "
                    "[0, 1), got ") +
        text);
  }
}

Corruption CorruptLoopClosures(const G2oGraph& graph,
                               const CorruptionOptions& options) {
  CheckOutlierFraction(options.fraction);
  std::vector<int> loop_closures;
  for (size_t e = 0; e < graph.edges.size(); ++e) {
    if (IsLoopClosure(graph.edges[e])) loop_closures.push_back(static_cast<int>(e));
  }
  if (loop_closures.empty()) {
    throw InputError(graph.path, 0,
                     "no loop closures (relative-pose edges between poses "
                     "whose ids are not consecutive): nothing to corrupt");
  }
  std::vector<int> se2_poses, se3_poses;
  for (const G2oVertex& v : graph.vertices) {
    if (v.type == G2oVertexType::kSE2) se2_poses.push_back(v.id);
    if (v.type == G2oVertexType::kSE3Quat) se3_poses.push_back(v.id);
  }
  for (int e : loop_closures) {
    const std::vector<int>& poses =
        graph.edges[e].type == G2oEdgeType::kSE2 ? se2_poses : se3_poses;
    if (!HasNonConsecutivePair(poses)) {
      throw InputError(graph.path, graph.edges[e].line,
                       "a loop closure between poses that are not vertices "
                       "of its kind");
    }
  }
  // Outliers of each kind of pose are drawn within that kind's extent.
  const std::map<int, Eigen::Vector3d> positions = PosePositions(graph);
  const Eigen::Vector3d se2_extent = Extent(se2_poses, positions);
  const Eigen::Vector3d se3_extent = Extent(se3_poses, positions);

  Corruption corruption;
  corruption.graph = graph;
  corruption.loop_closures = static_cast<int>(loop_closures.size());
  const int count = static_cast<int>(
      std::lround(options.fraction * static_cast<double>(loop_closures.size())));
  std::mt19937_64 rng(options.seed);
  if (options.mode == CorruptionMode::kReplace) {
    // The first `count` of a partial Fisher-Yates shuffle.
    std::vector<int> order = loop_closures;
    for (int k = 0; k < count; ++k) {
      std::uniform_int_distribution<size_t> pick(k, order.size() - 1);
      std::swap(order[k], order[pick(rng)]);
      G2oEdge& edge = corruption.graph.edges[order[k]];
      edge.measurement = RandomRelativePose(
          edge.type, edge.type == G2oEdgeType::kSE2 ? se2_extent : se3_extent,
          rng);
      corruption.outliers.push_back(order[k]);
    }
    std::sort(corruption.outliers.begin(), corruption.outliers.end());
    return corruption;
  }
  std::uniform_int_distribution<size_t> pick_template(0, loop_closures.size() - 1);
  for (int k = 0; k < count; ++k) {
    const G2oEdge& model = graph.edges[loop_closures[pick_template(rng)]];
    const std::vector<int>& poses =
        model.type == G2oEdgeType::kSE2 ? se2_poses : se3_poses;
    std::uniform_int_distribution<size_t> pick_pose(0, poses.size() - 1);
    int from = 0, to = 0;
    do {
      from = poses[pick_pose(rng)];
      to = poses[pick_pose(rng)];
    } while (from == to || std::abs(static_cast<long>(from) - to) == 1);
    G2oEdge edge;
    edge.type = model.type;
    edge.vertices = {from, to};
    edge.measurement = RandomRelativePose(
        model.type, model.type == G2oEdgeType::kSE2 ? se2_extent : se3_extent,
        rng);
    edge.information = model.information;
    corruption.outliers.push_back(static_cast<int>(corruption.graph.edges.size()));
    corruption.graph.edges.push_back(std::move(edge));
  }
  return corruption;
}

void WriteOutlierList(const Corruption& corruption,
                      const CorruptionOptions& options,
                      const std::string& path) {
  AtomicFile file(path);
  std::ostream& out = file.stream();
  char text[160];
  std::snprintf(text, sizeof(text),
                "# outliers injected by lieslam corrupt: mode %s, fraction %g "
                "of %d loop closures, seed %llu\n",
                CorruptionModeName(options.mode), options.fraction,
                corruption.loop_closures,
                static_cast<unsigned long long>(options.seed));
  out << text << "index,from,to\n";
  for (int e : corruption.outliers) {
    const G2oEdge& edge = corruption.graph.edges[e];
    out << e << ',' << edge.vertices[0] << ',' << edge.vertices[1] << '\n';
  }
  file.Commit();
}

}  // namespace lieslam
