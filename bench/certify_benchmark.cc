#include "bench/certify_benchmark.h"

#include <chrono>
#include <cstdio>
#include <stdexcept>

#include "lieslam/io/g2o.h"
#include "lieslam/pgo/certification.h"
#include "lieslam/solver/timing.h"

namespace lieslam {

CertifyBenchmarkRow RunCertifyBenchmark(const std::string& path, int repeats,
                                        CertifyOptions certify,
                                        InformationWeights weights) {
  certify.solve_from_pgo_start = true;
  PoseGraphOptions options;
  options.weights = weights;
  options.read.accept_block_positive_definite =
      weights == InformationWeights::kIsotropic;
  if (repeats < 1) throw std::invalid_argument("bench-certify: --repeats >= 1");
  std::vector<std::string> warnings;
  const G2oGraph graph = ReadG2o(path, options.read, &warnings);
  CertifyBenchmarkRow row;
  row.path = path;
  std::vector<double> chordal, staircase, eigenvalue, rounding,
      refinement, total, pgo;
  for (int run = 0; run < repeats; ++run) {
    const auto start = std::chrono::steady_clock::now();
    G2oGraph optimized;
    const CertifiedPoseGraph result =
        OptimizeG2oCertified(graph, options, certify, &optimized);
    // The pipeline without pgo's own comparison solve, which it also runs.
    const double pgo_seconds = result.from_pgo_start.solve.wall_time +
                               result.from_pgo_start.init_time;
    total.push_back(SecondsSince(start) - pgo_seconds);
    pgo.push_back(pgo_seconds);
    const CertificationResult& c = result.certificate.staircase;
    chordal.push_back(result.certificate.chordal_seconds);
    staircase.push_back(c.staircase_seconds);
    eigenvalue.push_back(c.eigenvalue_seconds);
    rounding.push_back(c.rounding_seconds);
    refinement.push_back(result.refinement_seconds);
    row.poses = static_cast<int>(c.rounded.rotations.size());
    row.edges = static_cast<int>(graph.edges.size());
    row.certified = c.certified;
    row.rank = c.rank;
    row.iterations = c.iterations;
    row.cg_iterations = c.cg_iterations;
    row.factorizations = c.factorizations;
  }
  row.chordal = Median(chordal);
  row.staircase = Median(staircase);
  row.eigenvalue = Median(eigenvalue);
  row.rounding = Median(rounding);
  row.refinement = Median(refinement);
  row.total = Median(total);
  row.pgo = Median(pgo);
  return row;
}

std::string CertifyBenchmarkHeader() {
  return "| file | poses | edges | certified | rank | steps | CG iterations | "
         "factorizations | chordal | staircase | eigenvalue | rounding | "
         "refinement | total | pgo alone |\n|---|---|---|---|---|---|---|---|"
         "---|---|---|---|---|---|---|";
}

std::string CertifyBenchmarkLine(const CertifyBenchmarkRow& row) {
  char line[512];
  std::snprintf(line, sizeof(line),
                "| %s | %d | %d | %s | %d | %d | %d | %d | %.3f | %.3f | %.3f | "
                "%.3f | %.3f | %.3f | %.3f |",
                row.path.c_str(), row.poses, row.edges,
                row.certified ? "yes" : "no", row.rank, row.iterations,
                row.cg_iterations, row.factorizations, row.chordal,
                row.staircase, row.eigenvalue, row.rounding, row.refinement,
                row.total, row.pgo);
  return line;
}

}  // namespace lieslam
