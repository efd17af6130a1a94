#include "lieslam/solver/chi_squared.h"

#include <cmath>
#include <stdexcept>
#include <string>

namespace lieslam {
namespace {

// Regularized lower incomplete gamma P(a, x) for a > 0, x > 0: the power
// series x^a e^-x / Gamma(a+1) sum_n x^n / ((a+1)...(a+n)) below x = a + 1,
// where it converges fastest, and 1 - Q(a, x) with Q's continued fraction
// (evaluated by the modified Lentz method) above, where the series would
// need about x terms.
double LowerRegularizedGamma(double a, double x) {
  const double log_prefactor = a * std::log(x) - x - std::lgamma(a);
  constexpr double kEpsilon = 1e-16;
  if (x < a + 1) {
    double term = 1 / a;
    double sum = term;
    for (int n = 1; n < 1000; ++n) {
      term *= x / (a + n);
      sum += term;
      if (term < sum * kEpsilon) break;
    }
    return sum * std::exp(log_prefactor);
  }
  // Q(a, x) = e^-x x^a / Gamma(a) * 1 / (x + 1 - a - 1 (1 - a) / (x + 3 - a
  // - 2 (2 - a) / (x + 5 - a - ...))).
  constexpr double kTiny = 1e-300;
  double b = x + 1 - a;
  double c = 1 / kTiny;
  double d = 1 / b;
  double fraction = d;
  for (int n = 1; n < 1000; ++n) {
    const double an = -n * (n - a);
    b += 2;
    d = an * d + b;
    if (std::fabs(d) < kTiny) d = kTiny;
    c = b + an / c;
    if (std::fabs(c) < kTiny) c = kTiny;
    d = 1 / d;
    const double delta = d * c;
    fraction *= delta;
    if (std::fabs(delta - 1) < kEpsilon) break;
  }
  return 1 - std::exp(log_prefactor) * fraction;
}

}  // namespace

double ChiSquaredCdf(int dof, double x) {
  if (dof < 1) {
    throw std::invalid_argument("chi-squared: " + std::to_string(dof) +
                                " degrees of freedom (expected >= 1)");
  }
  if (!(x > 0)) return 0;
  return LowerRegularizedGamma(0.5 * dof, 0.5 * x);
}

double ChiSquaredQuantile(int dof, double probability) {
  if (!(probability > 0 && probability < 1)) {
    throw std::invalid_argument("chi-squared quantile: probability " +
                                std::to_string(probability) +
                                " is not in (0, 1)");
  }
  // Bisection on the monotone CDF: the bracket [0, hi] is doubled until it
  // holds the quantile, then halved to a relative 1e-13.
  double lo = 0;
  double hi = dof + 10.0;
  while (ChiSquaredCdf(dof, hi) < probability) hi *= 2;
  while (hi - lo > 1e-13 * hi) {
    const double mid = 0.5 * (lo + hi);
    (ChiSquaredCdf(dof, mid) < probability ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

}  // namespace lieslam
