// Reading, solving (from one start or several) and writing g2o pose graphs:
// the command-level operations over PoseGraph.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <memory>
#include <ostream>
#include <string>
#include <utility>
#include <vector>

#include "lieslam/io/atomic_file.h"
#include "lieslam/io/tum.h"
#include "lieslam/pgo/certification.h"
#include "lieslam/pgo/pose_graph.h"
#include "lieslam/solver/marginals.h"
#include "lieslam/solver/timing.h"

namespace lieslam {

PoseGraphSummary OptimizeG2o(const std::string& path,
                             const PoseGraphOptions& options,
                             G2oGraph* optimized) {
  std::vector<std::string> warnings;
  G2oGraph graph = ReadG2o(path, options.read, &warnings);
  if (options.gnc && !options.gnc->known_edges_path.empty()) {
    PoseGraphOptions with_list = options;
    with_list.gnc->known_edges =
        ReadEdgeIndices(options.gnc->known_edges_path,
                        static_cast<int>(graph.edges.size()));
    with_list.gnc->known_edges_path.clear();
    return OptimizeG2o(std::move(graph), with_list, optimized, warnings);
  }
  return OptimizeG2o(std::move(graph), options, optimized, warnings);
}

PoseGraphSummary OptimizeG2o(G2oGraph graph, const PoseGraphOptions& options,
                             G2oGraph* optimized,
                             const std::vector<std::string>& warnings) {
  // The file's matrices, which the optimized graph keeps: `lieslam certify`
  // of the output measures it against the input's own certificate.
  std::vector<Eigen::MatrixXd> file_information;
  if (options.weights == InformationWeights::kIsotropic) {
    for (const G2oEdge& edge : graph.edges) {
      file_information.push_back(edge.information);
    }
    UseIsotropicInformation(options.information, &graph);
  } else if (options.read.accept_block_positive_definite) {
    RequirePositiveDefiniteInformation(graph);
  }
  PoseGraphSummary summary;
  std::unique_ptr<PoseGraph> kept;
  if (RequestedStart(options) != InitStrategy::kCompare) {
    kept = std::make_unique<PoseGraph>(std::move(graph), options);
    summary = kept->Optimize();
  } else {
    std::vector<InitStrategy> strategies = {InitStrategy::kSpanningTree,
                                            InitStrategy::kChordal};
    if (graph.has_vertex_lines) {
      strategies.insert(strategies.begin(), InitStrategy::kFile);
    }
    struct Solved {
      PoseGraphSummary summary;
      std::unique_ptr<PoseGraph> pose_graph;
    };
    MultiStart<Solved> starts = SolveFromEach<Solved>(
        strategies, [&](InitStrategy strategy, StartRun* run) {
          PoseGraphOptions strategy_options = options;
          strategy_options.initialization = strategy;
          Solved solved;
          solved.pose_graph = std::make_unique<PoseGraph>(graph, strategy_options);
          solved.summary = solved.pose_graph->Optimize();
          run->init_time = solved.summary.init_time;
          run->report = solved.summary.solve;
          return solved;
        });
    summary = std::move(starts.solution.summary);
    kept = std::move(starts.solution.pose_graph);
    summary.comparison = std::move(starts.runs);
  }
  *optimized = kept->graph();
  for (size_t e = 0; e < file_information.size(); ++e) {
    optimized->edges[e].information = std::move(file_information[e]);
  }
  if (options.marginals) {
    const auto start = std::chrono::steady_clock::now();
    try {
      summary.marginals = kept->VertexCovariances(*options.marginals);
      summary.marginals_time = SecondsSince(start);
    } catch (const SingularInformationError& error) {
      summary.marginals_error = error.what();
    }
  }
  summary.notes.insert(summary.notes.begin(), warnings.begin(), warnings.end());
  return summary;
}

namespace {

// Below this variance factor the inliers' chi2 is a tenth of what their
// information predicts or less. The bundled graphs where the default
// thresholds keep outliers are far below it (intel 0.012, parking-garage
// 4.5e-5), those where they work mostly above (MIT 0.69, manhattan 0.61,
// smallGrid3D 0.45; sphere2500, 0.050, works below it).
constexpr double kLooseThreshold = 0.1;

}  // namespace

std::vector<std::string> SummaryLines(const PoseGraphSummary& s) {
  const auto counts = [](const std::vector<std::pair<std::string, int>>& c) {
    std::string text;
    for (const auto& [tag, count] : c) {
      text += (text.empty() ? "" : ", ") + tag + " " + std::to_string(count);
    }
    return text.empty() ? std::string("none") : text;
  };
  char buffer[512];
  std::vector<std::string> lines;
  lines.push_back("vertices: " + std::to_string(s.num_vertices) + " (" +
                  counts(s.vertex_counts) + ")");
  lines.push_back("edges: " + std::to_string(s.num_edges) + " (" +
                  counts(s.edge_counts) + ")");
  lines.push_back("landmarks: " + std::to_string(s.num_landmarks));
  lines.insert(lines.end(), s.notes.begin(), s.notes.end());
  std::snprintf(buffer, sizeof(buffer), "initial cost: %.17g (chi2 %.17g)",
                s.solve.initial_cost, 2 * s.solve.initial_cost);
  lines.push_back(buffer);
  std::snprintf(buffer, sizeof(buffer), "final cost: %.17g (chi2 %.17g)",
                s.solve.final_cost, 2 * s.solve.final_cost);
  lines.push_back(buffer);
  lines.push_back("iterations: " + std::to_string(s.solve.iterations));
  lines.push_back("termination: " + TerminationWithMessage(s.solve));
  lines.push_back(ConvergenceLine(s));
  std::snprintf(buffer, sizeof(buffer),
                "time: total %.6f s, evaluation (residuals and Jacobians) "
                "%.6f s, linear solver %.6f s",
                s.solve.wall_time, s.solve.evaluation_time,
                s.solve.linear_solver_time);
  lines.push_back(buffer);
  std::snprintf(buffer, sizeof(buffer), "initialization time: %.6f s (%s)",
                s.init_time, InitStrategyName(s.initialization));
  lines.push_back(buffer);
  if (s.gnc) {
    const GncReport& g = *s.gnc;
    std::snprintf(buffer, sizeof(buffer),
                  "gnc: %s, %d weight updates (final mu %.6g), %d "
                  "Levenberg-Marquardt iterations, weights converged: %s, "
                  "%.6f s",
                  GncSurrogateName(g.surrogate), g.outer_iterations,
                  g.final_mu, g.inner_iterations, g.converged ? "yes" : "no",
                  g.time);
    lines.push_back(buffer);
    std::snprintf(buffer, sizeof(buffer),
                  "loop closures: kept %d, rejected %d (of %d); other edges "
                  "rejected: %d; known inliers: %d",
                  g.loop_closures - g.rejected_loop_closures,
                  g.rejected_loop_closures, g.loop_closures,
                  g.rejected_edges - g.rejected_loop_closures,
                  g.known_inliers);
    lines.push_back(buffer);
    std::snprintf(buffer, sizeof(buffer),
                  "inliers' variance factor (chi2 per degree of freedom): "
                  "%.3g%s",
                  g.variance_factor,
                  g.variance_factor > 0 && g.variance_factor < kLooseThreshold
                      ? "; the information is under-confident and the "
                        "chi-squared thresholds are loose: a smaller "
                        "--inlier_probability fits the data better"
                      : "");
    lines.push_back(buffer);
  }
  for (const StartRun& c : s.comparison) {
    std::snprintf(buffer, sizeof(buffer),
                  "compare: %-13s initial cost %.6e  final cost %.15e  "
                  "iterations %d  init %.6f s  solve %.6f s  %s",
                  InitStrategyName(c.strategy), c.report.initial_cost,
                  c.report.final_cost, c.report.iterations, c.init_time,
                  c.report.wall_time, TerminationWithMessage(c.report).c_str());
    lines.push_back(buffer);
  }
  if (!s.comparison.empty()) {
    lines.push_back(std::string("compare: kept ") +
                    InitStrategyName(s.initialization) +
                    " (lowest final cost)");
  }
  return lines;
}

std::string ConvergenceLine(const PoseGraphSummary& summary) {
  return ConvergenceStatus(summary.solve.converged, TerminationWithMessage(summary.solve));
}

void WriteG2oFile(const G2oGraph& graph, const std::string& path,
                  const std::string& status,
                  const std::vector<EdgeOutcome>& edges, bool keep_rejected) {
  AtomicFile file(path);
  if (!status.empty()) file.stream() << "# " << status << '\n';
  std::vector<bool> rejected;
  for (const EdgeOutcome& e : edges) rejected.push_back(!e.inlier);
  if (keep_rejected || rejected.empty()) {
    WriteG2o(graph, file.stream(), rejected);
  } else {
    G2oGraph kept = graph;
    kept.edges.clear();
    for (size_t e = 0; e < graph.edges.size(); ++e) {
      if (!rejected[e]) kept.edges.push_back(graph.edges[e]);
    }
    WriteG2o(kept, file.stream());
  }
  file.Commit();
}

void WriteEdgeReport(const G2oGraph& graph,
                     const std::vector<EdgeOutcome>& edges,
                     const std::string& path, const std::string& status) {
  AtomicFile file(path);
  std::ostream& out = file.stream();
  out << "# chi2 = |r|^2 of the whitened residual at the solution, threshold "
         "c^2 its inlier bound, weight the robust solve's"
      << (status.empty() ? "" : "; " + status) << '\n';
  out << "index,from,to,tag,chi2,threshold,weight,inlier,known\n";
  char buffer[128];
  for (const EdgeOutcome& o : edges) {
    const G2oEdge& e = graph.edges[o.index];
    out << o.index << ',' << e.vertices[0] << ',';
    if (e.vertices.size() > 1) out << e.vertices[1];
    std::snprintf(buffer, sizeof(buffer), ",%s,%.17g,%.17g,%.17g,%d,%d\n",
                  G2oTag(e.type), o.chi2, o.threshold, o.weight,
                  o.inlier ? 1 : 0, o.known ? 1 : 0);
    out << buffer;
  }
  file.Commit();
}

void WriteVertexCovariances(const std::vector<VertexCovariance>& marginals,
                            MarginalsFrame frame, Perturbation perturbation,
                            const std::string& path, const std::string& status) {
  long dimension = 0;
  for (const VertexCovariance& c : marginals) {
    dimension = std::max<long>(dimension, c.covariance.rows());
  }
  AtomicFile file(path);
  std::ostream& out = file.stream();
  out << "# marginal covariance of each vertex at the solution, "
      << (frame == MarginalsFrame::kTangent
              ? std::string("in the tangent of the ") +
                    PerturbationName(perturbation) +
                    " perturbation (rotation first)"
              : std::string("in the pose axes (attitude about the body axes, "
                            "position along the world axes)"))
      << "; upper triangle row by row; held vertices (the gauge) are exact"
      << (status.empty() ? "" : "; " + status) << '\n';
  out << "id,tag,dimension,held";
  for (long r = 0; r < dimension; ++r) {
    for (long c = r; c < dimension; ++c) out << ",c_" << r << '_' << c;
  }
  out << '\n';
  char buffer[32];
  for (const VertexCovariance& v : marginals) {
    const long n = v.covariance.rows();
    out << v.id << ',' << G2oTag(v.type) << ',' << n << ','
        << (v.held ? 1 : 0);
    for (long r = 0; r < dimension; ++r) {
      for (long c = r; c < dimension; ++c) {
        out << ',';
        if (r >= n || c >= n) continue;
        std::snprintf(buffer, sizeof(buffer), "%.17g", v.covariance(r, c));
        out << buffer;
      }
    }
    out << '\n';
  }
  file.Commit();
}

void WriteTrajectory(const G2oGraph& graph, const std::string& path,
                     TrajectoryFormat format, const std::string& status) {
  std::vector<const G2oVertex*> poses;
  for (const G2oVertex& v : graph.vertices) {
    if (IsPose(v.type)) poses.push_back(&v);
  }
  std::sort(
      poses.begin(), poses.end(),
      [](const G2oVertex* a, const G2oVertex* b) { return a->id < b->id; });
  AtomicFile file(path);
  std::ostream& out = file.stream();
  if (format == TrajectoryFormat::kTum && !status.empty()) {
    out << "# " << status << '\n';
  }
  char buffer[64];
  const auto number = [&buffer](double x) {
    std::snprintf(buffer, sizeof(buffer), "%.17g", x);
    return std::string(buffer);
  };
  for (const G2oVertex* v : poses) {
    SE3d pose;
    if (v->type == G2oVertexType::kSE3Quat) {
      pose = SE3FromG2o(v->estimate);
    } else {
      pose = SE3d(Eigen::Quaterniond(Eigen::AngleAxisd(
                      v->estimate(2), Eigen::Vector3d::UnitZ())),
                  Eigen::Vector3d(v->estimate(0), v->estimate(1), 0.0));
    }
    const Eigen::Vector3d t = pose.vector(0);
    if (format == TrajectoryFormat::kTum) {
      WriteTumLine(out, v->id, pose);
    } else {
      const Eigen::Matrix3d c = pose.rotation();
      for (int r = 0; r < 3; ++r) {
        out << (r ? " " : "") << number(c(r, 0)) << ' ' << number(c(r, 1))
            << ' ' << number(c(r, 2)) << ' ' << number(t(r));
      }
      out << '\n';
    }
  }
  file.Commit();
}

}  // namespace lieslam
