// SE(3): pose T = [[C, t], [0, 1]]. Storage [qx qy qz qw, tx ty tz];
// tangent [phi, rho]. Group operations: sek3.h with K = 1, B = 0.
#ifndef LIESLAM_LIE_SE3_H_
#define LIESLAM_LIE_SE3_H_

#include "lieslam/lie/sek3.h"

namespace lieslam {

template <typename Scalar, typename Access = Owned>
using SE3 = SEK3<Scalar, 1, 0, Access>;

using SE3d = SE3<double>;

// Tangent offsets of SE(3).
namespace se3 {
constexpr int kRot = 0;
constexpr int kTrans = 3;
// Ambient (storage) offsets.
constexpr int kQuaternionStorage = 0;
constexpr int kTranslationStorage = 4;
}  // namespace se3

}  // namespace lieslam

#endif  // LIESLAM_LIE_SE3_H_
