// Selected inversion on CHOLMOD's supernodal Cholesky factor.
//
// With P H P^T = L L^T (H = J^T J, P the fill-reducing permutation) and
// Z = (P H P^T)^{-1}: Z L = L^{-T} is upper triangular and L^T Z = L^{-1}
// lower triangular with diagonal blocks L_JJ^{-1}. For a supernode with
// columns J (w of them, L_JJ lower triangular) and below-diagonal rows R
// (m of them, L_RJ), the (R, J) block of the first and the (J, J) block of
// the second give, with U = L_RJ L_JJ^{-1} (m x w):
//   Z_RJ = -Z_RR U,
//   Z_JJ = L_JJ^{-T} L_JJ^{-1} - U^T Z_RJ.
// The rows R of a supernode form a clique of the factor's graph (its update
// to the ancestors is what the supernodal factorization scatters), so Z_RR
// lies on the pattern of supernodes to the right, already computed when the
// supernodes are processed from last to first. Z is kept on the factor's
// pattern only, in the factor's own supernodal layout: the cost is that of
// the factorization's dense updates (about twice its flops), and for a
// chain-like problem linear in its length.
#include "lieslam/solver/marginals.h"

#include <cholmod.h>
#include <cholmod_camd.h>
#include <dlfcn.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <string>

#include "lieslam/solver/blas.h"
#include "lieslam/solver/timing.h"
#include "src/solver/cholmod_view.h"

namespace lieslam {
namespace {

// A pivot L_jj^2 below this fraction of H_jj means that column j of J is a
// combination of the columns eliminated before it to within 1e-5 of its
// norm (1e-10 of its squared norm): the covariance along it would carry fewer than 6 of the 16 digits
// of the data, and at a true singularity (an unfixed gauge) the ratio is at
// rounding level, 1e-16 times the conditioning of the rest.
constexpr double kSingularPivotRatio = 1e-10;

// One cholmod_common per computation, finished on every path.
struct Cholmod {
  cholmod_common common;
  cholmod_sparse* normal = nullptr;
  cholmod_factor* factor = nullptr;
  Cholmod() {
    cholmod_start(&common);
    // Failures come back as exceptions with the block named; CHOLMOD's own
    // stderr lines would only repeat them without it.
    common.print = 0;
  }
  ~Cholmod() {
    if (factor != nullptr) cholmod_free_factor(&factor, &common);
    if (normal != nullptr) cholmod_free_sparse(&normal, &common);
    cholmod_finish(&common);
  }
};

// The upper triangle of J^T J.
cholmod_sparse* NormalEquations(const ceres::CRSMatrix& jacobian,
                                cholmod_common* common) {
  cholmod_sparse jt = TransposedJacobianView(jacobian);
  cholmod_sparse* full = cholmod_aat(&jt, nullptr, 0, 1, common);
  cholmod_sparse* upper = cholmod_copy(full, 1, 1, common);
  cholmod_free_sparse(&full, common);
  return upper;
}

// The supernodal factor's arrays (CHOLMOD_INT), read-only.
struct SupernodalFactor {
  explicit SupernodalFactor(const cholmod_factor& f)
      : n(static_cast<int>(f.n)),
        num_supernodes(static_cast<int>(f.nsuper)),
        first_column(static_cast<const int*>(f.super)),
        row_start(static_cast<const int*>(f.pi)),
        value_start(static_cast<const int*>(f.px)),
        rows(static_cast<const int*>(f.s)),
        values(static_cast<const double*>(f.x)),
        permutation(static_cast<const int*>(f.Perm)) {}
  int width(int k) const { return first_column[k + 1] - first_column[k]; }
  int height(int k) const { return row_start[k + 1] - row_start[k]; }
  int n, num_supernodes;
  const int *first_column, *row_start, *value_start, *rows;
  const double* values;
  const int* permutation;  // permuted index -> original column
};

// The BLAS-3 kernels of the process's BLAS: the one CHOLMOD's supernodal
// factorization calls (libcholmod brings it, so it is always loaded), found
// as lieslam/solver/blas.h finds it. Its optimized kernels run the dense
// updates about three times faster than Eigen's portable ones here
// (docs/PERFORMANCE.md, "Marginal covariances").
struct Blas {
  using Gemm = void (*)(const char*, const char*, const int*, const int*,
                        const int*, const double*, const double*, const int*,
                        const double*, const int*, const double*, double*,
                        const int*);
  using Symm = void (*)(const char*, const char*, const int*, const int*,
                        const double*, const double*, const int*,
                        const double*, const int*, const double*, double*,
                        const int*);
  using Trsm = void (*)(const char*, const char*, const char*, const char*,
                        const int*, const int*, const double*, const double*,
                        const int*, double*, const int*);
  Blas()
      : gemm(reinterpret_cast<Gemm>(dlsym(RTLD_DEFAULT, "dgemm_"))),
        symm(reinterpret_cast<Symm>(dlsym(RTLD_DEFAULT, "dsymm_"))),
        trsm(reinterpret_cast<Trsm>(dlsym(RTLD_DEFAULT, "dtrsm_"))) {
    if (gemm == nullptr || symm == nullptr || trsm == nullptr) {
      throw std::logic_error("marginals: no BLAS (dgemm_, dsymm_, dtrsm_) "
                             "loaded with CHOLMOD");
    }
  }
  Gemm gemm;
  Symm symm;
  Trsm trsm;
};

// Z on the factor's pattern, by the recurrences at the top of the file.
// Only the supernodes flagged in `needed` (closed under taking ancestors)
// are computed.
std::vector<double> SelectedInverse(const SupernodalFactor& f,
                                    size_t num_values,
                                    const std::vector<int>& column_supernode,
                                    const std::vector<char>& needed) {
  static const Blas blas;
  const double one = 1.0, minus_one = -1.0, zero = 0.0;
  std::vector<double> z(num_values);
  std::vector<int> position(f.n, -1);
  int max_height = 0, max_width = 0;
  for (int k = 0; k < f.num_supernodes; ++k) {
    max_height = std::max(max_height, f.height(k));
    max_width = std::max(max_width, f.width(k));
  }
  std::vector<double> zrr(static_cast<size_t>(max_height) * max_height);
  std::vector<double> u(static_cast<size_t>(max_height) * max_width);
  std::vector<double> inverse(static_cast<size_t>(max_width) * max_width);
  for (int k = f.num_supernodes - 1; k >= 0; --k) {
    if (!needed[k]) continue;
    const int w = f.width(k), height = f.height(k), m = height - w;
    const int* r = f.rows + f.row_start[k] + w;  // the rows R, ascending
    const double* l = f.values + f.value_start[k];  // [L_JJ; L_RJ], ld height
    double* zk = z.data() + f.value_start[k];       // [Z_JJ; Z_RJ], ld height
    // Gather the lower triangle of Z_RR (ld m) from the supernodes that own
    // its columns; `position` maps a row to its place in the current owner.
    int owner = -1;
    for (int b = 0; b < m; ++b) {
      const int t = column_supernode[r[b]];
      if (t != owner) {
        owner = t;
        for (int q = 0; q < f.height(t); ++q) {
          position[f.rows[f.row_start[t] + q]] = q;
        }
      }
      const double* column = z.data() + f.value_start[t] +
                             static_cast<size_t>(r[b] - f.first_column[t]) *
                                 f.height(t);
      double* gathered = zrr.data() + static_cast<size_t>(b) * m;
      for (int a = b; a < m; ++a) gathered[a] = column[position[r[a]]];
    }
    // inverse = L_JJ^{-1} (ld w).
    std::fill(inverse.begin(), inverse.begin() + static_cast<size_t>(w) * w, 0.0);
    for (int c = 0; c < w; ++c) inverse[static_cast<size_t>(c) * w + c] = 1.0;
    blas.trsm("L", "L", "N", "N", &w, &w, &one, l, &height, inverse.data(), &w);
    // Z_JJ = L_JJ^{-T} L_JJ^{-1}.
    blas.gemm("T", "N", &w, &w, &w, &one, inverse.data(), &w, inverse.data(),
              &w, &zero, zk, &height);
    if (m == 0) continue;
    // U = L_RJ L_JJ^{-1} (ld m).
    for (int c = 0; c < w; ++c) {
      std::copy(l + static_cast<size_t>(c) * height + w,
                l + static_cast<size_t>(c + 1) * height,
                u.data() + static_cast<size_t>(c) * m);
    }
    blas.trsm("R", "L", "N", "N", &m, &w, &one, l, &height, u.data(), &m);
    // Z_RJ = -Z_RR U; Z_JJ -= U^T Z_RJ.
    blas.symm("L", "L", &m, &w, &minus_one, zrr.data(), &m, u.data(), &m,
              &zero, zk + w, &height);
    blas.gemm("T", "N", &w, &w, &m, &minus_one, u.data(), &m, zk + w, &height,
              &one, zk, &height);
  }
  return z;
}

// A few requested blocks (at most this many tangent coordinates in all) are
// ordered last, so that their covariance lies in the last supernodes and the
// selected inversion has almost nothing to do (one block: the NEES). More
// would be eliminated after everything they connect to, and the dense
// trailing block that makes would cost more than the inversion saves.
constexpr int kMaxCoordinatesOrderedLast = 100;

// The fill-reducing permutation of the columns of J: CAMD on the graph of
// the blocks (two blocks adjacent when a residual involves both; a tenth of
// the scalar graph's size or less), with the blocks flagged in `last` in a
// second constraint set when given, expanded to the blocks' columns.
std::vector<int> BlockOrdering(const ceres::CRSMatrix& jacobian,
                               const std::vector<int>& block_start,
                               const std::vector<int>& column_block,
                               const std::vector<int>* last,
                               cholmod_common* common) {
  const int num_blocks = static_cast<int>(block_start.size()) - 1;
  // The block pattern of J^T (blocks x distinct row patterns); CAMD orders
  // its product with its transpose, the block graph of J^T J.
  std::vector<int> column_start = {0}, row_blocks, blocks_of_row;
  std::vector<int> previous;
  for (int r = 0; r < jacobian.num_rows; ++r) {
    blocks_of_row.clear();
    for (int e = jacobian.rows[r]; e < jacobian.rows[r + 1]; ++e) {
      blocks_of_row.push_back(column_block[jacobian.cols[e]]);
    }
    std::sort(blocks_of_row.begin(), blocks_of_row.end());
    blocks_of_row.erase(std::unique(blocks_of_row.begin(), blocks_of_row.end()),
                        blocks_of_row.end());
    if (blocks_of_row.empty() || blocks_of_row == previous) continue;
    row_blocks.insert(row_blocks.end(), blocks_of_row.begin(),
                      blocks_of_row.end());
    column_start.push_back(static_cast<int>(row_blocks.size()));
    previous = blocks_of_row;
  }
  cholmod_sparse pattern =
      CholmodView(num_blocks, static_cast<int>(column_start.size()) - 1,
                  column_start.data(), row_blocks.data(), nullptr);
  std::vector<int> block_order(num_blocks);
  std::vector<int> constraint_sets;
  if (last != nullptr) constraint_sets = *last;
  if (!cholmod_camd(&pattern, nullptr, 0,
                    last != nullptr ? constraint_sets.data() : nullptr,
                    block_order.data(), common)) {
    throw std::runtime_error("marginals: CHOLMOD could not order J^T J");
  }
  std::vector<int> order;
  order.reserve(jacobian.num_cols);
  for (int a : block_order) {
    for (int c = block_start[a]; c < block_start[a + 1]; ++c) order.push_back(c);
  }
  return order;
}

}  // namespace

Marginals::Marginals(const ceres::CRSMatrix& jacobian,
                     std::vector<int> block_sizes,
                     const std::vector<int>& blocks,
                     const std::vector<std::pair<int, int>>& off_diagonal)
    : block_sizes_(std::move(block_sizes)) {
  const int num_blocks = static_cast<int>(block_sizes_.size());
  std::vector<int> block_start(num_blocks + 1, 0);
  for (int a = 0; a < num_blocks; ++a) {
    if (block_sizes_[a] <= 0) {
      throw std::invalid_argument("marginals: block sizes must be positive");
    }
    block_start[a + 1] = block_start[a] + block_sizes_[a];
  }
  if (block_start.back() != jacobian.num_cols || jacobian.num_cols == 0) {
    throw std::invalid_argument(
        "marginals: the block sizes sum to " +
        std::to_string(block_start.back()) + ", the Jacobian has " +
        std::to_string(jacobian.num_cols) + " columns");
  }
  // The requested blocks (diagonal, or in a pair), flagged with 1.
  std::vector<int> requested(num_blocks, 0);
  for (int a : blocks) {
    if (a < 0 || a >= num_blocks) {
      throw std::invalid_argument("marginals: no block " + std::to_string(a));
    }
    requested[a] = 1;
  }
  for (const auto& [a, b] : off_diagonal) {
    if (a == b || a < 0 || b < 0 || a >= num_blocks || b >= num_blocks) {
      throw std::invalid_argument("marginals: off-diagonal pair (" +
                                  std::to_string(a) + ", " + std::to_string(b) +
                                  ") is not two distinct blocks");
    }
    requested[a] = requested[b] = 1;
  }
  int requested_coordinates = 0;
  for (int a = 0; a < num_blocks; ++a) {
    requested_coordinates += requested[a] * block_sizes_[a];
  }
  std::vector<int> column_block(jacobian.num_cols);
  for (int a = 0; a < num_blocks; ++a) {
    std::fill(column_block.begin() + block_start[a],
              column_block.begin() + block_start[a + 1], a);
  }
  // The block and coordinate of a column, for messages.
  const auto describe = [&](int column) {
    const int a = column_block[column];
    return "coordinate " + std::to_string(column - block_start[a]) +
           " of block " + std::to_string(a) + " (of " +
           std::to_string(num_blocks) + ")";
  };

  Cholmod cholmod;
  cholmod_common& common = cholmod.common;
  common.supernodal = CHOLMOD_SUPERNODAL;
  common.nmethods = 1;
  common.method[0].ordering = CHOLMOD_GIVEN;
  auto start = std::chrono::steady_clock::now();
  cholmod.normal = NormalEquations(jacobian, &common);
  const bool order_last = requested_coordinates <= kMaxCoordinatesOrderedLast &&
                          requested_coordinates < jacobian.num_cols;
  std::vector<int> order = BlockOrdering(jacobian, block_start, column_block,
                                         order_last ? &requested : nullptr,
                                         &common);
  cholmod.factor =
      cholmod_analyze_p(cholmod.normal, order.data(), nullptr, 0, &common);
  timing_.analyze = SecondsSince(start);
  if (cholmod.factor == nullptr) {
    throw std::runtime_error("marginals: CHOLMOD could not analyze J^T J");
  }
  start = std::chrono::steady_clock::now();
  cholmod_factorize(cholmod.normal, cholmod.factor, &common);
  timing_.factorize = SecondsSince(start);
  const cholmod_factor& factor = *cholmod.factor;
  timing_.nonzeros_in_factor = common.lnz;
  if (common.status == CHOLMOD_NOT_POSDEF || factor.minor < factor.n) {
    const int column = static_cast<const int*>(factor.Perm)[factor.minor];
    throw SingularInformationError(
        "marginals: J^T J is singular: " + describe(column) +
        " is not determined by the measurements (an unfixed gauge or an "
        "unobserved state)");
  }
  if (common.status != CHOLMOD_OK || !factor.is_super) {
    throw std::runtime_error("marginals: CHOLMOD failed to factorize J^T J");
  }
  const SupernodalFactor f(factor);
  // H_jj, the squared column norms of J, for the pivot test.
  std::vector<double> column_norm2(jacobian.num_cols, 0.0);
  for (size_t e = 0; e < jacobian.values.size(); ++e) {
    column_norm2[jacobian.cols[e]] += jacobian.values[e] * jacobian.values[e];
  }
  std::vector<int> column_supernode(f.n);
  for (int k = 0; k < f.num_supernodes; ++k) {
    const int height = f.height(k);
    // The recurrences and the look-ups below rely on each supernode's rows
    // ascending, as CHOLMOD's symbolic factorization leaves them.
    if (!std::is_sorted(f.rows + f.row_start[k],
                        f.rows + f.row_start[k] + height)) {
      throw std::logic_error("marginals: CHOLMOD's supernode rows unsorted");
    }
    for (int c = 0; c < f.width(k); ++c) {
      const int j = f.first_column[k] + c;
      column_supernode[j] = k;
      const double pivot = f.values[f.value_start[k] + c * height + c];
      const int column = f.permutation[j];
      if (!(pivot * pivot > kSingularPivotRatio * column_norm2[column])) {
        char ratio[32];
        std::snprintf(ratio, sizeof(ratio), "%.1e",
                      pivot * pivot / column_norm2[column]);
        throw SingularInformationError(
            "marginals: J^T J is singular to working precision: " +
            describe(column) +
            " is not determined by the measurements (an unfixed gauge or an "
            "unobserved state; pivot " + ratio + " of its information)");
      }
    }
  }

  // Where entry (p, q) of H^{-1} (original order) is stored: column
  // min(P p, P q) of Z at row max(P p, P q), in the supernode that owns the
  // column; the supernodes holding requested entries are flagged. Throws for
  // entries off the factor's pattern.
  std::vector<int> permuted(f.n);
  for (int j = 0; j < f.n; ++j) permuted[f.permutation[j]] = j;
  std::vector<char> needed(f.num_supernodes, 0);
  const auto locate = [&](int a, int b) {
    std::vector<size_t> where;
    where.reserve(static_cast<size_t>(block_sizes_[a]) * block_sizes_[b]);
    for (int q = 0; q < block_sizes_[b]; ++q) {
      for (int p = 0; p < block_sizes_[a]; ++p) {
        int i = permuted[block_start[a] + p], j = permuted[block_start[b] + q];
        if (i < j) std::swap(i, j);
        const int t = column_supernode[j];
        const int* first = f.rows + f.row_start[t];
        const int* last = first + f.height(t);
        const int* row = std::lower_bound(first, last, i);
        if (row == last || *row != i) {
          throw std::invalid_argument(
              "marginals: the covariance of blocks " + std::to_string(a) +
              " and " + std::to_string(b) +
              " is not on the factor's pattern (they share no residual)");
        }
        needed[t] = 1;
        where.push_back(f.value_start[t] +
                        static_cast<size_t>(j - f.first_column[t]) *
                            f.height(t) +
                        (row - first));
      }
    }
    return where;
  };
  std::vector<std::vector<size_t>> diagonal_where(num_blocks);
  for (int a : blocks) {
    if (diagonal_where[a].empty()) diagonal_where[a] = locate(a, a);
  }
  std::vector<std::vector<size_t>> pair_where;
  for (const auto& [a, b] : off_diagonal) pair_where.push_back(locate(a, b));
  // Z_RR of a supernode lies in its ancestors, the owners of its rows R
  // (higher-numbered): close the flags upwards.
  for (int k = 0; k < f.num_supernodes; ++k) {
    if (!needed[k]) continue;
    for (int q = f.width(k); q < f.height(k); ++q) {
      needed[column_supernode[f.rows[f.row_start[k] + q]]] = 1;
    }
  }

  start = std::chrono::steady_clock::now();
  const std::vector<double> z =
      SelectedInverse(f, factor.xsize, column_supernode, needed);
  timing_.invert = SecondsSince(start);

  start = std::chrono::steady_clock::now();
  const auto gather = [&](int a, int b, const std::vector<size_t>& where) {
    Eigen::MatrixXd block(block_sizes_[a], block_sizes_[b]);
    for (Eigen::Index e = 0; e < block.size(); ++e) block(e) = z[where[e]];
    return block;
  };
  diagonal_.resize(num_blocks);
  for (int a = 0; a < num_blocks; ++a) {
    if (diagonal_where[a].empty()) continue;
    const Eigen::MatrixXd block = gather(a, a, diagonal_where[a]);
    // Both triangles come from the same stored entries; make the symmetry
    // exact for callers that factorize the block.
    diagonal_[a] = 0.5 * (block + block.transpose());
  }
  for (size_t k = 0; k < off_diagonal.size(); ++k) {
    const auto& [a, b] = off_diagonal[k];
    off_diagonal_[{a, b}] = gather(a, b, pair_where[k]);
  }
  timing_.extract = SecondsSince(start);
}

const Eigen::MatrixXd& Marginals::Block(int a) const {
  if (a < 0 || a >= num_blocks() || diagonal_[a].size() == 0) {
    throw std::out_of_range("marginals: block " + std::to_string(a) +
                            " was not requested");
  }
  return diagonal_[a];
}

Eigen::MatrixXd Marginals::Block(int a, int b) const {
  if (a == b) return Block(a);
  const auto found = off_diagonal_.find({a, b});
  if (found != off_diagonal_.end()) return found->second;
  const auto transposed = off_diagonal_.find({b, a});
  if (transposed != off_diagonal_.end()) return transposed->second.transpose();
  throw std::out_of_range("marginals: blocks " + std::to_string(a) + " and " +
                          std::to_string(b) + " were not requested");
}

std::vector<Eigen::MatrixXd> CovarianceBlocks(
    ceres::Problem& problem, const std::vector<const double*>& blocks,
    int threads, MarginalsTiming* timing) {
  std::vector<double*> all;
  problem.GetParameterBlocks(&all);
  ceres::Problem::EvaluateOptions evaluate;
  evaluate.num_threads = threads;
  std::vector<int> sizes;
  std::map<const double*, int> index;
  for (double* block : all) {
    if (problem.IsParameterBlockConstant(block)) continue;
    index[block] = static_cast<int>(sizes.size());
    evaluate.parameter_blocks.push_back(block);
    sizes.push_back(problem.ParameterBlockTangentSize(block));
  }
  std::vector<int> wanted;
  for (const double* block : blocks) {
    const auto found = index.find(block);
    if (found == index.end()) {
      throw std::invalid_argument(
          "marginals: a requested block is not a variable block of the "
          "problem");
    }
    wanted.push_back(found->second);
  }
  if (wanted.empty()) return {};
  // Two OpenBLAS threads on the small dense blocks of a busy 2-core machine
  // made the call 2.5 to 5 times slower than one (docs/PERFORMANCE.md,
  // "Marginal covariances"); the solves bound them the same way.
  SetBlasThreads(threads);
  ceres::CRSMatrix jacobian;
  if (!problem.Evaluate(evaluate, nullptr, nullptr, nullptr, &jacobian) ||
      !std::all_of(jacobian.values.begin(), jacobian.values.end(),
                   [](double v) { return std::isfinite(v); })) {
    throw std::runtime_error(
        "marginals: the Jacobian cannot be evaluated (or is not finite) at "
        "the current estimate");
  }
  const Marginals marginals(jacobian, std::move(sizes), wanted);
  if (timing != nullptr) *timing = marginals.timing();
  std::vector<Eigen::MatrixXd> covariances;
  for (int a : wanted) covariances.push_back(marginals.Block(a));
  return covariances;
}

}  // namespace lieslam
