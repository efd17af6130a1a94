// The certification benchmark behind `lieslam bench-certify`: the whole
// `pgo --certify` pipeline (lieslam/pgo/certification.h) per g2o file,
// repeated, with the median of each stage: chordal start, staircase,
// eigenvalue, rounding, refinement under pgo's objective, and the
// staircase's work (outer steps, CG iterations, factorizations); next to
// pgo's own solve from its chordal start, the cost of answering without a
// certificate.
#ifndef LIESLAM_BENCH_CERTIFY_BENCHMARK_H_
#define LIESLAM_BENCH_CERTIFY_BENCHMARK_H_

#include <string>
#include <vector>

#include "lieslam/pgo/certification.h"
#include "lieslam/pgo/pose_graph.h"

namespace lieslam {

struct CertifyBenchmarkRow {
  std::string path;
  int poses = 0;
  int edges = 0;
  bool certified = false;
  int rank = 0;
  int iterations = 0;  // outer steps
  int cg_iterations = 0;
  int factorizations = 0;
  // Medians over the repeats (s).
  double chordal = 0.0;
  double staircase = 0.0;
  double eigenvalue = 0.0;
  double rounding = 0.0;
  double refinement = 0.0;
  double total = 0.0;
  double pgo = 0.0;
};

// `certify` as the command's flags give it, pgo's objective with `weights`
// (kIsotropic reads files whose information is positive definite only
// blockwise, as pgo does); the comparison solve from pgo's start is always
// run (its time is the last column, not in the total).
CertifyBenchmarkRow RunCertifyBenchmark(const std::string& path, int repeats,
                                        CertifyOptions certify,
                                        InformationWeights weights);

std::string CertifyBenchmarkHeader();
std::string CertifyBenchmarkLine(const CertifyBenchmarkRow& row);

}  // namespace lieslam

#endif  // LIESLAM_BENCH_CERTIFY_BENCHMARK_H_
