// The certification benchmark behind `lieslam bench-certify`: the whole
// `pgo --certify` pipeline (lieslam/pgo/certification.h) per g2o file,
// repeated, with the median of each stage: chordal start, staircase (and of
// it Ceres's linear solver, one factorization per iteration: the floor),
// eigenvalue, rounding, refinement under pgo's objective; next to pgo's own
// solve from its chordal start, the cost of answering without a certificate.
#ifndef LIESLAM_BENCH_CERTIFY_BENCHMARK_H_
#define LIESLAM_BENCH_CERTIFY_BENCHMARK_H_

#include <string>
#include <vector>

namespace lieslam {

struct CertifyBenchmarkRow {
  std::string path;
  int poses = 0;
  int edges = 0;
  bool certified = false;
  int rank = 0;
  int iterations = 0;
  // Medians over the repeats (s).
  double chordal = 0.0;
  double staircase = 0.0;
  double linear_solver = 0.0;
  double eigenvalue = 0.0;
  double rounding = 0.0;
  double refinement = 0.0;
  double total = 0.0;
  double pgo = 0.0;
};

CertifyBenchmarkRow RunCertifyBenchmark(const std::string& path, int repeats);

std::string CertifyBenchmarkHeader();
std::string CertifyBenchmarkLine(const CertifyBenchmarkRow& row);

}  // namespace lieslam

#endif  // LIESLAM_BENCH_CERTIFY_BENCHMARK_H_
