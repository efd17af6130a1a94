// SO(3): attitude only. Storage [qx qy qz qw]; tangent phi.
// The group operations live in sek3.h (K = 0, B = 0); see there for formulas.
#ifndef LIESLAM_LIE_SO3_H_
#define LIESLAM_LIE_SO3_H_

#include "lieslam/lie/sek3.h"

namespace lieslam {

template <typename Scalar, typename Access = Owned>
using SO3 = SEK3<Scalar, 0, 0, Access>;

using SO3d = SO3<double>;

}  // namespace lieslam

#endif  // LIESLAM_LIE_SO3_H_
