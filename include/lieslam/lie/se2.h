// SE(2): storage [cos theta, sin theta, tx, ty]; tangent [phi, rho_x, rho_y].
// Operations: sek2.h with K = 1.
#ifndef LIESLAM_LIE_SE2_H_
#define LIESLAM_LIE_SE2_H_

#include "lieslam/lie/sek2.h"

namespace lieslam {

template <typename Scalar, typename Access = Owned>
using SE2 = SEK2<Scalar, 1, Access>;

using SE2d = SE2<double>;

namespace se2 {
constexpr int kRot = 0;
constexpr int kTrans = 1;
}  // namespace se2

}  // namespace lieslam

#endif  // LIESLAM_LIE_SE2_H_
