// SO(2): storage [cos theta, sin theta]; tangent phi. Operations: sek2.h.
#ifndef LIESLAM_LIE_SO2_H_
#define LIESLAM_LIE_SO2_H_

#include "lieslam/lie/sek2.h"

namespace lieslam {

template <typename Scalar, typename Access = Owned>
using SO2 = SEK2<Scalar, 0, Access>;

using SO2d = SO2<double>;

}  // namespace lieslam

#endif  // LIESLAM_LIE_SO2_H_
