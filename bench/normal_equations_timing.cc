#include "bench/normal_equations_timing.h"

#include <cholmod.h>

#include <chrono>
#include <stdexcept>
#include <vector>

#include "lieslam/solver/timing.h"
#include "src/solver/cholmod_view.h"

namespace lieslam {

const char* FillOrderingName(FillOrdering ordering) {
  switch (ordering) {
    case FillOrdering::kAmd:
      return "amd";
    case FillOrdering::kMetis:
      return "metis";
    case FillOrdering::kNesdis:
      return "nesdis";
  }
  return "";
}

NormalEquationsTiming TimeNormalEquations(const ceres::CRSMatrix& jacobian,
                                          FillOrdering ordering,
                                          bool allow_supernodal, int runs) {
  cholmod_common common;
  cholmod_start(&common);
  common.nmethods = 1;
  common.method[0].ordering = ordering == FillOrdering::kAmd ? CHOLMOD_AMD
                              : ordering == FillOrdering::kMetis
                                  ? CHOLMOD_METIS
                                  : CHOLMOD_NESDIS;
  common.postorder = 1;
  common.supernodal = allow_supernodal ? CHOLMOD_AUTO : CHOLMOD_SIMPLICIAL;
  cholmod_sparse jt = TransposedJacobianView(jacobian);

  NormalEquationsTiming timing;
  std::vector<double> normal_seconds, factor_seconds;
  cholmod_sparse* upper = nullptr;
  for (int run = 0; run < runs; ++run) {
    if (upper != nullptr) cholmod_free_sparse(&upper, &common);
    const auto start = std::chrono::steady_clock::now();
    cholmod_sparse* full = cholmod_aat(&jt, nullptr, 0, 1, &common);
    upper = cholmod_copy(full, 1, 1, &common);
    normal_seconds.push_back(SecondsSince(start));
    cholmod_free_sparse(&full, &common);
  }
  auto start = std::chrono::steady_clock::now();
  cholmod_factor* factor = cholmod_analyze(upper, &common);
  timing.analyze_seconds = SecondsSince(start);
  timing.nonzeros_in_factor = common.lnz;
  timing.flops = common.fl;
  bool positive_definite = true;
  for (int run = 0; run < runs; ++run) {
    start = std::chrono::steady_clock::now();
    cholmod_factorize(upper, factor, &common);
    factor_seconds.push_back(SecondsSince(start));
    positive_definite = positive_definite && common.status == CHOLMOD_OK &&
                        factor->minor == factor->n;
  }
  timing.supernodal = factor->is_super;
  cholmod_free_factor(&factor, &common);
  cholmod_free_sparse(&upper, &common);
  cholmod_finish(&common);
  if (!positive_definite) {
    throw std::runtime_error("J^T J is not positive definite");
  }
  timing.normal_equations_seconds = Median(normal_seconds);
  timing.factorize_seconds = Median(factor_seconds);
  return timing;
}

}  // namespace lieslam
