// Storage policies shared by the group templates: a group either owns its
// coefficients or is a view (Eigen::Map) over a raw parameter block, like
// Sophus's Map<SE3>. Factors read Ceres parameter blocks through
// ConstMap views without copying.
#ifndef LIESLAM_LIE_STORAGE_H_
#define LIESLAM_LIE_STORAGE_H_

#include <Eigen/Core>
#include <type_traits>

namespace lieslam {

struct Owned {};
struct MutableMap {};
struct ConstMap {};

namespace internal {

template <class Plain, class Access>
struct StorageOf;
template <class Plain>
struct StorageOf<Plain, Owned> {
  using type = Plain;
};
template <class Plain>
struct StorageOf<Plain, MutableMap> {
  using type = Eigen::Map<Plain>;
};
template <class Plain>
struct StorageOf<Plain, ConstMap> {
  using type = Eigen::Map<const Plain>;
};

template <class Scalar, class Access>
using PointerOf = std::conditional_t<std::is_same<Access, ConstMap>::value,
                                     const Scalar*, Scalar*>;

}  // namespace internal

// A row-major fixed-size matrix, the layout of Ceres Jacobians. Eigen only
// allows column-major storage for a single column, which has the same memory
// layout.
template <typename Scalar, int Rows, int Cols>
using RowMajorMatrix =
    Eigen::Matrix<Scalar, Rows, Cols,
                  Cols == 1 ? Eigen::ColMajor : Eigen::RowMajor>;

}  // namespace lieslam

#endif  // LIESLAM_LIE_STORAGE_H_
