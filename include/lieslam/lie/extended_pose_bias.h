// The 15-DOF state of the thesis (Chapter 5): SE_2(3) x R^3 x R^3, attitude,
// velocity, position, gyro bias, accelerometer bias. As a 13x13 matrix:
// blkdiag([[C, v, r], [0, 1, 0], [0, 0, 1]], [[I, b_g], [0, 1]],
// [[I, b_a], [0, 1]]). Both X Exp(d) and Exp(d) X change the biases by +d_b.
// Storage [qx qy qz qw, v, r, b_g, b_a] (16 doubles); tangent
// [phi, nu, rho, beta_g, beta_a]. Group operations: sek3.h, K = 2, B = 2.
#ifndef LIESLAM_LIE_EXTENDED_POSE_BIAS_H_
#define LIESLAM_LIE_EXTENDED_POSE_BIAS_H_

#include "lieslam/lie/sek3.h"

namespace lieslam {

template <typename Scalar, typename Access = Owned>
using ExtendedPoseBias = SEK3<Scalar, 2, 2, Access>;

using ExtendedPoseBiasd = ExtendedPoseBias<double>;

namespace epb {
// Tangent offsets.
constexpr int kRot = 0;
constexpr int kVel = 3;
constexpr int kPos = 6;
constexpr int kGyroBias = 9;
constexpr int kAccelBias = 12;
constexpr int kDof = 15;
// Index of each vector in SEK3::vector(i) and SEK3::bias(j).
constexpr int kVelocity = 0;
constexpr int kPosition = 1;
constexpr int kGyro = 0;
constexpr int kAccel = 1;
}  // namespace epb

}  // namespace lieslam

#endif  // LIESLAM_LIE_EXTENDED_POSE_BIAS_H_
