#include "bench/robust_benchmark.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <exception>
#include <map>
#include <set>
#include <tuple>

#include "lieslam/io/g2o.h"
#include "lieslam/io/g2o_lie.h"
#include "lieslam/pgo/pose_graph.h"
#include "lieslam/solver/timing.h"

namespace lieslam {
namespace {

using Positions = std::map<int, Eigen::Vector3d>;

Positions PosePositions(const G2oGraph& graph) {
  Positions positions;
  for (const G2oVertex& v : graph.vertices) {
    if (v.type == G2oVertexType::kSE2) {
      positions[v.id] = Eigen::Vector3d(v.estimate(0), v.estimate(1), 0);
    } else if (v.type == G2oVertexType::kSE3Quat) {
      positions[v.id] = v.estimate.head<3>();
    }
  }
  return positions;
}

double Diameter(const Positions& positions) {
  std::vector<Eigen::Vector3d> points;
  for (const auto& [id, p] : positions) points.push_back(p);
  double largest = 0;
  for (size_t a = 0; a < points.size(); ++a) {
    for (size_t b = a + 1; b < points.size(); ++b) {
      largest = std::max(largest, (points[a] - points[b]).squaredNorm());
    }
  }
  return std::sqrt(largest);
}

PoseGraphOptions MethodOptions(const std::string& method,
                               const RobustBenchmarkOptions& options) {
  PoseGraphOptions pose_graph;
  pose_graph.solve.max_iterations = options.max_iterations;
  pose_graph.inlier_probability = options.inlier_probability;
  if (method == "gnc_tls" || method == "gnc_gm") {
    GncOptions gnc;
    gnc.surrogate = method == "gnc_tls" ? GncSurrogate::kTruncatedLeastSquares
                                        : GncSurrogate::kGemanMcClure;
    gnc.known =
        options.known_odometry ? KnownInliers::kOdometry : KnownInliers::kNone;
    pose_graph.gnc = gnc;
  } else {
    pose_graph.robust = ParseRobustLoss(method);
  }
  return pose_graph;
}

}  // namespace

std::vector<RobustTrial> RunRobustBenchmark(
    const std::string& path, const RobustBenchmarkOptions& options,
    const std::function<void(const RobustTrial&)>& done) {
  std::vector<std::string> warnings;
  const G2oGraph clean = ReadG2o(path, G2oReadOptions(), &warnings);
  const PoseGraphOptions plain;
  G2oGraph solved;
  std::vector<double> reference_times;
  for (int run = 0; run < std::max(1, options.reference_runs); ++run) {
    const PoseGraphSummary s = OptimizeG2o(clean, plain, &solved);
    reference_times.push_back(s.init_time + s.solve.wall_time);
  }
  const double reference_time = Median(reference_times);
  const Positions reference = PosePositions(solved);
  const double diameter = Diameter(reference);

  std::vector<RobustTrial> trials;
  for (const double fraction : options.fractions) {
    for (const std::uint64_t seed : options.seeds) {
      CorruptionOptions corruption_options;
      corruption_options.fraction = fraction;
      corruption_options.seed = seed;
      corruption_options.mode = options.mode;
      const Corruption corruption =
          CorruptLoopClosures(clean, corruption_options);
      const std::set<int> outliers(corruption.outliers.begin(),
                                   corruption.outliers.end());
      for (const std::string& method : options.methods) {
        RobustTrial trial;
        trial.file = path;
        trial.fraction = fraction;
        trial.seed = seed;
        trial.method = method;
        trial.outliers = static_cast<int>(outliers.size());
        trial.diameter = diameter;
        trial.reference_time = reference_time;
        try {
          G2oGraph estimate;
          const PoseGraphSummary s = OptimizeG2o(
              corruption.graph, MethodOptions(method, options), &estimate);
          trial.time = s.init_time + (s.gnc ? s.gnc->time : s.solve.wall_time);
          trial.converged =
              s.solve.converged && (!s.gnc || s.gnc->converged);
          int kept = 0, kept_right = 0, inliers = 0;
          for (const EdgeOutcome& o : s.edges) {
            if (!IsLoopClosure(corruption.graph.edges[o.index])) continue;
            ++trial.loop_closures;
            const bool inlier = outliers.count(o.index) == 0;
            inliers += inlier;
            kept += o.inlier;
            kept_right += o.inlier && inlier;
          }
          trial.precision = kept ? static_cast<double>(kept_right) / kept : 0;
          trial.recall =
              inliers ? static_cast<double>(kept_right) / inliers : 1;
          const Positions positions = PosePositions(estimate);
          double sum = 0;
          for (const auto& [id, p] : reference) {
            sum += (positions.at(id) - p).squaredNorm();
          }
          trial.rms = std::sqrt(sum / static_cast<double>(reference.size()));
        } catch (const std::exception& error) {
          trial.error = error.what();
        }
        done(trial);
        trials.push_back(trial);
      }
    }
  }
  return trials;
}

std::string RobustTrialHeader() {
  return "file,fraction,seed,method,loop_closures,outliers,precision,recall,"
         "rms,diameter,rms_over_diameter,time,reference_time,converged,error";
}

std::string RobustTrialLine(const RobustTrial& t) {
  char buffer[512];
  std::snprintf(buffer, sizeof(buffer),
                "%s,%g,%llu,%s,%d,%d,%.6f,%.6f,%.6g,%.6g,%.6g,%.6f,%.6f,%d,",
                t.file.c_str(), t.fraction,
                static_cast<unsigned long long>(t.seed), t.method.c_str(),
                t.loop_closures, t.outliers, t.precision, t.recall, t.rms,
                t.diameter, t.rms / t.diameter, t.time, t.reference_time,
                t.converged ? 1 : 0);
  std::string error = t.error;
  std::replace(error.begin(), error.end(), ',', ';');
  return buffer + error;
}

std::string RobustSummaryTable(const std::vector<RobustTrial>& trials) {
  std::map<std::tuple<std::string, double, std::string>,
           std::vector<const RobustTrial*>>
      groups;
  std::vector<std::tuple<std::string, double, std::string>> order;
  for (const RobustTrial& t : trials) {
    const auto key = std::make_tuple(t.file, t.fraction, t.method);
    if (groups[key].empty()) order.push_back(key);
    groups[key].push_back(&t);
  }
  std::string table =
      "| graph | outliers | method | trials | precision | recall | RMS / "
      "diameter (mean) | (largest) | under 1% | time / outlier-free |\n"
      "|---|---|---|---|---|---|---|---|---|---|\n";
  char buffer[512];
  for (const auto& key : order) {
    const std::vector<const RobustTrial*>& group = groups[key];
    double precision = 0, recall = 0, mean = 0, largest = 0;
    int under = 0, failed = 0;
    std::vector<double> times;
    for (const RobustTrial* t : group) {
      if (!t->error.empty()) {
        ++failed;
        continue;
      }
      precision += t->precision;
      recall += t->recall;
      const double relative = t->rms / t->diameter;
      mean += relative;
      largest = std::max(largest, relative);
      under += relative < 0.01;
      times.push_back(t->time);
    }
    const double n = std::max<size_t>(1, group.size() - failed);
    std::string name = std::get<0>(key);
    name = name.substr(name.find_last_of('/') + 1);
    std::snprintf(buffer, sizeof(buffer),
                  "| %s | %.0f%% | %s | %zu%s | %.2f%% | %.2f%% | %.3f%% | "
                  "%.3f%% | %d | %.1f |\n",
                  name.c_str(), 100 * std::get<1>(key), std::get<2>(key).c_str(),
                  group.size(),
                  failed ? (" (" + std::to_string(failed) + " failed)").c_str()
                         : "",
                  100 * precision / n, 100 * recall / n, 100 * mean / n,
                  100 * largest, under,
                  times.empty() ? 0.0
                                : Median(times) / group.front()->reference_time);
    table += buffer;
  }
  return table;
}

}  // namespace lieslam
