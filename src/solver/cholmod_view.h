// A cholmod_sparse header over arrays that the caller owns (CHOLMOD_INT,
// sorted, packed): no copy. A Ceres CRSMatrix J is J^T in compressed
// columns, so its rows, cols and values arrays view J^T directly.
#ifndef LIESLAM_SRC_SOLVER_CHOLMOD_VIEW_H_
#define LIESLAM_SRC_SOLVER_CHOLMOD_VIEW_H_

#include <cholmod.h>

#include <ceres/crs_matrix.h>

namespace lieslam {

// `values` null: a pattern-only matrix.
inline cholmod_sparse CholmodView(int num_rows, int num_columns,
                                  const int* column_start, const int* row_index,
                                  const double* values) {
  cholmod_sparse view{};
  view.nrow = num_rows;
  view.ncol = num_columns;
  view.nzmax = column_start[num_columns];
  view.p = const_cast<int*>(column_start);
  view.i = const_cast<int*>(row_index);
  view.x = const_cast<double*>(values);
  view.stype = 0;
  view.itype = CHOLMOD_INT;
  view.xtype = values == nullptr ? CHOLMOD_PATTERN : CHOLMOD_REAL;
  view.dtype = CHOLMOD_DOUBLE;
  view.sorted = 1;
  view.packed = 1;
  return view;
}

// J^T of a Jacobian in compressed rows.
inline cholmod_sparse TransposedJacobianView(const ceres::CRSMatrix& jacobian) {
  return CholmodView(jacobian.num_cols, jacobian.num_rows,
                     jacobian.rows.data(), jacobian.cols.data(),
                     jacobian.values.data());
}

}  // namespace lieslam

#endif  // LIESLAM_SRC_SOLVER_CHOLMOD_VIEW_H_
