#include "src/pgo/riemannian_trust_region.h"

#include <Eigen/CholmodSupport>
#include <Eigen/Eigenvalues>
#include <Eigen/SparseCholesky>
#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "lieslam/lie/stiefel_manifold.h"

namespace lieslam {
namespace {

// Work matrices of at most 3 rows and kMaxStiefelRank columns: no heap.
using Block = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, 3, kMaxStiefelRank>;
using Row = Eigen::Matrix<double, 1, Eigen::Dynamic, Eigen::RowMajor, 1, kMaxStiefelRank>;
using Square = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, 3, 3>;

// Below this fraction of the first radius, rejected steps have shrunk the
// region to rounding level: stop.
constexpr double kSmallestRadius = 1e-12;

double Inner(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b) {
  return a.cwiseProduct(b).sum();
}

// (G)^{-1/2} A for the d x r block A (G = A A^T): the polar factor of A^T.
void PolarRows(Eigen::Block<Eigen::MatrixXd> a) {
  const Square gram = a * a.transpose();
  const Eigen::SelfAdjointEigenSolver<Square> eigen(gram);
  const Eigen::Matrix<double, Eigen::Dynamic, 1, 0, 3, 1> inverse_root =
      eigen.eigenvalues().cwiseSqrt().cwiseInverse();
  const Square inverse_root_gram =
      eigen.eigenvectors() * inverse_root.asDiagonal() * eigen.eigenvectors().transpose();
  const Block polar = inverse_root_gram * a;
  a = polar;
}

// Proj_V(Z) in place for blocks of D rows, column by column over all poses
// (the storage order: a pose's block is D rows of each of r columns), first
// the products Z_i V_i^T, then Z_i -= sym(Z_i V_i^T) V_i. The per-pose
// small-matrix form spent a third of the staircase on parking-garage.
template <int D>
void ProjectBlocks(const Eigen::MatrixXd& v, Eigen::MatrixXd* z) {
  const Eigen::Index rows = v.rows(), n = rows / D;
  std::vector<double> products(static_cast<size_t>(n) * D * D, 0.0);
  for (Eigen::Index c = 0; c < v.cols(); ++c) {
    const double* vc = v.col(c).data();
    const double* zc = z->col(c).data();
    for (Eigen::Index i = 0; i < n; ++i) {
      double* p = products.data() + D * D * i;
      for (int a = 0; a < D; ++a) {
        for (int b = 0; b < D; ++b) p[D * a + b] += zc[D * i + a] * vc[D * i + b];
      }
    }
  }
  for (Eigen::Index i = 0; i < n; ++i) {
    double* p = products.data() + D * D * i;
    for (int a = 0; a < D; ++a) {
      for (int b = a + 1; b < D; ++b) {
        p[D * a + b] = p[D * b + a] = 0.5 * (p[D * a + b] + p[D * b + a]);
      }
    }
  }
  for (Eigen::Index c = 0; c < v.cols(); ++c) {
    const double* vc = v.col(c).data();
    double* zc = z->col(c).data();
    for (Eigen::Index i = 0; i < n; ++i) {
      const double* p = products.data() + D * D * i;
      double update[D];
      for (int a = 0; a < D; ++a) {
        update[a] = 0.0;
        for (int b = 0; b < D; ++b) update[a] += p[D * a + b] * vc[D * i + b];
      }
      for (int a = 0; a < D; ++a) zc[D * i + a] -= update[a];
    }
  }
}

// *product -= blockdiag(Lambda) Z for Lambda stacked D x (D n), column by
// column as ProjectBlocks.
template <int D>
void SubtractBlockProducts(const Eigen::MatrixXd& lambda, const Eigen::MatrixXd& z,
                           Eigen::MatrixXd* product) {
  const Eigen::Index n = z.rows() / D;
  for (Eigen::Index c = 0; c < z.cols(); ++c) {
    const double* zc = z.col(c).data();
    double* pc = product->col(c).data();
    for (Eigen::Index i = 0; i < n; ++i) {
      for (int a = 0; a < D; ++a) {
        double sum = 0.0;
        for (int b = 0; b < D; ++b) sum += lambda(a, D * i + b) * zc[D * i + b];
        pc[D * i + a] -= sum;
      }
    }
  }
}

}  // namespace

// The sparse data matrix M with F(X) = tr(X M X^T) (header comment). Per
// edge: kappa A A^T with A (N x d) = I on Y_j's columns and -R_ij on Y_i's;
// tau a a^T with a = +1 at t_j, -1 at t_i, -t_ij on Y_i's columns.
Eigen::SparseMatrix<double> DataMatrix(const IsotropicGraph& graph) {
  const int d = graph.dim;
  const int n = static_cast<int>(graph.vertex_of_pose.size());
  std::vector<Eigen::Triplet<double>> entries;
  entries.reserve(graph.edges.size() * (4 * d * d + (d + 2) * (d + 2)));
  for (const IsotropicEdge& e : graph.edges) {
    const int yi = TranslationColumn(e.i, d) + 1, yj = TranslationColumn(e.j, d) + 1;
    const Eigen::Matrix3d& r = e.rotation;
    const Eigen::Matrix3d rrt = r * r.transpose();  // I unless raw
    for (int a = 0; a < d; ++a) {
      entries.emplace_back(yj + a, yj + a, e.kappa);
      for (int b = 0; b < d; ++b) {
        entries.emplace_back(yi + a, yi + b, e.kappa * rrt(a, b));
        entries.emplace_back(yi + a, yj + b, -e.kappa * r(a, b));
        entries.emplace_back(yj + b, yi + a, -e.kappa * r(a, b));
      }
    }
    // a's nonzeros: (column, value).
    std::pair<int, double> a[5];
    int size = 0;
    a[size++] = {TranslationColumn(e.j, d), 1.0};
    a[size++] = {TranslationColumn(e.i, d), -1.0};
    for (int c = 0; c < d; ++c) a[size++] = {yi + c, -e.translation(c)};
    for (int p = 0; p < size; ++p) {
      for (int q = 0; q < size; ++q) {
        entries.emplace_back(a[p].first, a[q].first,
                             e.tau * a[p].second * a[q].second);
      }
    }
  }
  const int columns = (d + 1) * n;
  Eigen::SparseMatrix<double> m(columns, columns);
  m.setFromTriplets(entries.begin(), entries.end());
  return m;
}

struct LiftedProblem::Factors {
  Eigen::SimplicialLLT<SparseMatrix> laplacian;
  // P, factored on the first Precondition (Levenberg-Marquardt never asks).
  SparseMatrix shifted_data;
  Eigen::CholmodSupernodalLLT<SparseMatrix> preconditioner;
  int factorizations = 0;
  std::string path;
};

LiftedProblem::~LiftedProblem() = default;

LiftedProblem::LiftedProblem(const IsotropicGraph& graph, const SparseMatrix& data)
    : edges_(graph.edges),
      dim_(graph.dim),
      num_poses_(static_cast<int>(graph.vertex_of_pose.size())),
      factors_(std::make_unique<Factors>()) {
  const int d = dim_, n = num_poses_;
  // The permutation of certification.h's interleaved layout to [t; Y]:
  // t_i (index (d + 1) i) to i, Y_i's row a to n + d i + a.
  Eigen::VectorXi order((d + 1) * n);
  for (int i = 0; i < n; ++i) {
    order((d + 1) * i) = i;
    for (int a = 0; a < d; ++a) order((d + 1) * i + 1 + a) = n + d * i + a;
  }
  const Eigen::PermutationMatrix<Eigen::Dynamic> permutation(order);
  SparseMatrix ordered = permutation * data * permutation.transpose();
  rotation_block_ = ordered.bottomRightCorner(d * n, d * n);
  coupling_ = ordered.topRightCorner(n, d * n);
  if (n > 1) {
    factors_->laplacian.compute(SparseMatrix(ordered.block(1, 1, n - 1, n - 1)));
    if (factors_->laplacian.info() != Eigen::Success) {
      throw std::runtime_error(graph.path + ": certify: the translation "
                               "Laplacian is not positive definite");
    }
  }
  // Gershgorin: lambda_max(M) <= max_k sum_l |M_kl|.
  Eigen::VectorXd row_sums = Eigen::VectorXd::Zero(ordered.rows());
  for (int k = 0; k < ordered.outerSize(); ++k) {
    for (SparseMatrix::InnerIterator it(ordered, k); it; ++it) {
      row_sums(it.row()) += std::abs(it.value());
    }
  }
  const double shift = row_sums.maxCoeff() / kPreconditionerConditionNumber;
  for (int k = 0; k < ordered.rows(); ++k) ordered.coeffRef(k, k) += shift;
  factors_->shifted_data = std::move(ordered);
  factors_->path = graph.path;
}

int LiftedProblem::factorizations() const { return factors_->factorizations; }

LiftedProblem::Matrix LiftedProblem::OptimalTranslations(const Matrix& v) const {
  const int n = num_poses_;
  Matrix t = Matrix::Zero(n, v.cols());
  if (n == 1) return t;
  const Matrix rhs = -(coupling_ * v);
  t.bottomRows(n - 1) = factors_->laplacian.solve(rhs.bottomRows(n - 1));
  // One step of iterative refinement with dF/dt = 2 (L T + B V) from the
  // residuals: the solve's error enters tr(Lambda) to first order (Euler:
  // tr(Lambda) = F - <T, dF/dT> / 2), and L T + B V formed directly cancels
  // like f does (measured on parking-garage: tr(Lambda) 3.6e-9 below F
  // without this step).
  Matrix gradient = Matrix::Zero(n, v.cols());
  const int d = dim_;
  for (const IsotropicEdge& e : edges_) {
    const Row translation_residual =
        t.row(e.j) - t.row(e.i) - e.translation.head(d).transpose() * v.middleRows(d * e.i, d);
    gradient.row(e.j) += e.tau * translation_residual;
    gradient.row(e.i) -= e.tau * translation_residual;
  }
  t.bottomRows(n - 1) -= factors_->laplacian.solve(gradient.bottomRows(n - 1));
  return t;
}

double LiftedProblem::EvaluateResiduals(const Matrix& t, const Matrix& v,
                                        Matrix* gradient) const {
  // Per edge i -> j, transposed: E_R = Y_j^T - R_ij^T Y_i^T (d x r) and
  // e_t = t_j^T - t_i^T - t_ij^T Y_i^T (1 x r); F adds kappa |E_R|^2 +
  // tau |e_t|^2, and dF/dY's rows take 2 kappa E_R (Y_j) and
  // -2 (kappa R_ij E_R + tau t_ij e_t) (Y_i).
  const int d = dim_;
  gradient->setZero(v.rows(), v.cols());
  double f = 0.0;
  for (const IsotropicEdge& e : edges_) {
    const auto rij = e.rotation.topLeftCorner(d, d);
    const auto tij = e.translation.head(d);
    const auto yi = v.middleRows(d * e.i, d);
    const Block rotation_residual = v.middleRows(d * e.j, d) - rij.transpose() * yi;
    const Row translation_residual = t.row(e.j) - t.row(e.i) - tij.transpose() * yi;
    f += e.kappa * rotation_residual.squaredNorm() +
         e.tau * translation_residual.squaredNorm();
    gradient->middleRows(d * e.j, d) += 2.0 * e.kappa * rotation_residual;
    gradient->middleRows(d * e.i, d) -=
        2.0 * (e.kappa * rij * rotation_residual + e.tau * tij * translation_residual);
  }
  return f;
}

LiftedProblem::Matrix LiftedProblem::Multipliers(const Matrix& v,
                                                 const Matrix& gradient) const {
  const int d = dim_;
  Matrix lambda(d, d * num_poses_);
  for (int i = 0; i < num_poses_; ++i) {
    const Square product = v.middleRows(d * i, d) * gradient.middleRows(d * i, d).transpose();
    lambda.middleCols(d * i, d) = 0.25 * (product + product.transpose());
  }
  return lambda;
}

void LiftedProblem::Project(const Matrix& v, Matrix* z) const {
  if (dim_ == 2) {
    ProjectBlocks<2>(v, z);
  } else {
    ProjectBlocks<3>(v, z);
  }
}

LiftedProblem::Matrix LiftedProblem::Gradient(const Matrix& v,
                                              const Matrix& euclidean_gradient) const {
  Matrix gradient = euclidean_gradient;
  Project(v, &gradient);
  return gradient;
}

LiftedProblem::Matrix LiftedProblem::HessianProduct(const Matrix& v,
                                                    const Matrix& multipliers,
                                                    const Matrix& z) const {
  const int d = dim_;
  Matrix product = rotation_block_ * z;
  if (num_poses_ > 1) {
    // -B^T L^+ B Z, with L^+ B Z the translations T(Z) up to sign.
    const Matrix bz = coupling_ * z;
    Matrix t = Matrix::Zero(num_poses_, z.cols());
    t.bottomRows(num_poses_ - 1) = factors_->laplacian.solve(bz.bottomRows(num_poses_ - 1));
    product -= coupling_.transpose() * t;
  }
  if (d == 2) {
    SubtractBlockProducts<2>(multipliers, z, &product);
  } else {
    SubtractBlockProducts<3>(multipliers, z, &product);
  }
  product *= 2.0;
  Project(v, &product);
  return product;
}

LiftedProblem::Matrix LiftedProblem::Retract(const Matrix& v,
                                             const Matrix& z) const {
  Matrix next = v + z;
  for (int i = 0; i < num_poses_; ++i) PolarRows(next.middleRows(dim_ * i, dim_));
  return next;
}

LiftedProblem::Matrix LiftedProblem::Precondition(const Matrix& v,
                                                  const Matrix& r) const {
  Matrix rhs = Matrix::Zero(num_poses_ + r.rows(), r.cols());
  rhs.bottomRows(r.rows()) = r;
  if (factors_->factorizations == 0) {
    factors_->preconditioner.cholmod().print = 0;  // the failure is reported below
    factors_->preconditioner.compute(factors_->shifted_data);
    ++factors_->factorizations;
    if (factors_->preconditioner.info() != Eigen::Success) {
      throw std::runtime_error(factors_->path + ": certify: the preconditioner's "
                               "Cholesky factorization failed");
    }
  }
  Matrix z = factors_->preconditioner.solve(rhs).bottomRows(r.rows());
  Project(v, &z);
  return z;
}

LiftedProblem::Matrix LiftedProblem::RotationsOf(const Eigen::MatrixXd& x) const {
  const int d = dim_;
  Matrix v(d * num_poses_, x.rows());
  for (int i = 0; i < num_poses_; ++i) {
    v.middleRows(d * i, d) = x.middleCols((d + 1) * i + 1, d).transpose();
  }
  return v;
}

Eigen::MatrixXd LiftedProblem::LiftedOf(const Matrix& v) const {
  const int d = dim_;
  const Matrix t = OptimalTranslations(v);
  Eigen::MatrixXd x(v.cols(), (d + 1) * num_poses_);
  for (int i = 0; i < num_poses_; ++i) {
    x.col((d + 1) * i) = t.row(i).transpose();
    x.middleCols((d + 1) * i + 1, d) = v.middleRows(d * i, d).transpose();
  }
  return x;
}

TrustRegionSummary MinimizeTrustRegion(const LiftedProblem& problem,
                                       const TrustRegionOptions& options,
                                       Eigen::MatrixXd* v) {
  using Matrix = Eigen::MatrixXd;
  TrustRegionSummary summary;
  Matrix euclidean_gradient;
  double f = problem.Evaluate(*v, &euclidean_gradient);
  Matrix gradient = problem.Gradient(*v, euclidean_gradient);
  double gradient_norm = gradient.norm();
  const double gradient_stop =
      options.gradient_tolerance * std::max(1.0, gradient_norm);
  // The first radius is the preconditioned gradient step's length.
  double radius = -1.0, initial_radius = -1.0;
  for (;;) {
    summary.gradient_norm = gradient_norm;
    if (gradient_norm <= gradient_stop) {
      summary.converged = true;
      break;
    }
    if (summary.iterations >= options.max_iterations) break;
    ++summary.iterations;
    const Matrix multipliers = problem.Multipliers(*v, euclidean_gradient);
    // Steihaug-Toint tCG for min <g, eta> + 1/2 <eta, H eta> subject to
    // ||eta||_P <= radius. e_pe = <eta, P eta>, e_pd = <eta, P delta>,
    // d_pd = <delta, P delta>, with P the preconditioner's inverse operator.
    Matrix eta = Matrix::Zero(v->rows(), v->cols());
    Matrix h_eta = eta;
    Matrix residual = gradient;
    Matrix z = problem.Precondition(*v, residual);
    double z_r = Inner(z, residual);
    if (radius < 0) radius = initial_radius = std::sqrt(z_r);
    Matrix delta = -z;
    double e_pe = 0.0, e_pd = 0.0, d_pd = z_r;
    const double r0 = gradient_norm;
    // No model gradient below half the outer target is worth solving for.
    const double inner_stop =
        std::max(r0 * std::min(options.cg_kappa, std::pow(r0, options.cg_theta)),
                 0.5 * gradient_stop);
    bool hit_boundary = false;
    for (int j = 0; j < options.max_cg_iterations; ++j) {
      const Matrix h_delta = problem.HessianProduct(*v, multipliers, delta);
      ++summary.cg_iterations;
      const double curvature = Inner(delta, h_delta);
      const double alpha = z_r / curvature;
      const double e_pe_next = e_pe + 2.0 * alpha * e_pd + alpha * alpha * d_pd;
      if (curvature <= 0 || e_pe_next >= radius * radius) {
        // To the boundary along delta: ||eta + tau delta||_P = radius.
        const double tau =
            (-e_pd + std::sqrt(e_pd * e_pd + d_pd * (radius * radius - e_pe))) / d_pd;
        eta += tau * delta;
        h_eta += tau * h_delta;
        hit_boundary = true;
        break;
      }
      e_pe = e_pe_next;
      eta += alpha * delta;
      h_eta += alpha * h_delta;
      residual += alpha * h_delta;
      if (residual.norm() <= inner_stop) break;
      z = problem.Precondition(*v, residual);
      const double z_r_next = Inner(z, residual);
      const double beta = z_r_next / z_r;
      z_r = z_r_next;
      delta = -z + beta * delta;
      e_pd = beta * (e_pd + alpha * d_pd);
      d_pd = z_r + beta * beta * d_pd;
    }
    const Matrix candidate = problem.Retract(*v, eta);
    Matrix candidate_gradient;
    const double f_candidate = problem.Evaluate(candidate, &candidate_gradient);
    // Decreases regularized at the rounding level of f (as Manopt does), so
    // that rho stays meaningful when both are at machine precision.
    const double regularization =
        std::max(1.0, std::abs(f)) * std::numeric_limits<double>::epsilon() * 1e3;
    const double model_decrease = -Inner(gradient, eta) - 0.5 * Inner(eta, h_eta);
    const double rho =
        (f - f_candidate + regularization) / (model_decrease + regularization);
    if (rho < 0.25) {
      radius *= 0.25;
    } else if (rho > 0.75 && hit_boundary) {
      radius *= 2.0;
    }
    if (rho > 0.1) {
      const double change = f - f_candidate;
      *v = candidate;
      euclidean_gradient = std::move(candidate_gradient);
      f = f_candidate;
      gradient = problem.Gradient(*v, euclidean_gradient);
      gradient_norm = gradient.norm();
      if (std::abs(change) <= options.function_tolerance * std::abs(f)) {
        summary.gradient_norm = gradient_norm;
        summary.converged = true;
        break;
      }
    } else if (radius < kSmallestRadius * initial_radius) {
      break;  // the model cannot be trusted at any step length
    }
  }
  return summary;
}

}  // namespace lieslam
