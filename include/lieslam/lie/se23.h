// SE_2(3): extended pose X = [[C, v, r], [0, 1, 0], [0, 0, 1]] (attitude,
// velocity, position). Storage [qx qy qz qw, v, r]; tangent [phi, nu, rho].
// Group operations: sek3.h with K = 2, B = 0.
#ifndef LIESLAM_LIE_SE23_H_
#define LIESLAM_LIE_SE23_H_

#include "lieslam/lie/sek3.h"

namespace lieslam {

template <typename Scalar, typename Access = Owned>
using SE23 = SEK3<Scalar, 2, 0, Access>;

using SE23d = SE23<double>;

namespace se23 {
// Tangent offsets.
constexpr int kRot = 0;
constexpr int kVel = 3;
constexpr int kPos = 6;
// Index of each vector in SEK3::vector(i).
constexpr int kVelocity = 0;
constexpr int kPosition = 1;
}  // namespace se23

}  // namespace lieslam

#endif  // LIESLAM_LIE_SE23_H_
