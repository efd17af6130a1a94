// The chi-squared distribution with k degrees of freedom: its cumulative
// distribution P(k/2, x/2), the regularized lower incomplete gamma
// function, and its quantile. Inlier thresholds of whitened residuals (a
// residual of dimension k at the true state is chi-squared with k degrees
// of freedom) come from the quantile.
#ifndef LIESLAM_SOLVER_CHI_SQUARED_H_
#define LIESLAM_SOLVER_CHI_SQUARED_H_

namespace lieslam {

// P(X <= x) for X chi-squared with `dof` >= 1 degrees of freedom; 0 for
// x <= 0. Absolute error below 1e-14.
double ChiSquaredCdf(int dof, double x);

// The x with ChiSquaredCdf(dof, x) = probability, for 0 < probability < 1
// (throws std::invalid_argument otherwise, or for dof < 1), to a relative
// 1e-12.
double ChiSquaredQuantile(int dof, double probability);

}  // namespace lieslam

#endif  // LIESLAM_SOLVER_CHI_SQUARED_H_
