// Rectified stereo camera of thesis eq. (4.14) and its inverse, the
// relative-landmark pseudo-measurement of Section 4.2.3
// (docs/CONVENTIONS.md, "SE(3) gyro-velocity model and stereo camera").
//
// Frames: the camera frame c (z along the optical axis, x right, y down, the
// left camera's centre at the origin, the right one at x = baseline) is fixed
// on the vehicle (body) frame v by camera_in_vehicle = T_v_c = (C_v_c, t_v_c):
// p_v = C_v_c p_c + t_v_c. Starry Night stores C_c_v and rho_v_c_v, so
// C_v_c = C_c_v^T and t_v_c = rho_v_c_v; the thesis's (4.13) is
// r_c = C_bc^T (C_ab^T (p - r) - r_b^cz) with C_bc = C_v_c, r_b^cz = t_v_c.
//
// Projection (4.14) of p_c = [x y z] (z > 0):
//   g(p_c) = [fu x/z + cu, fv y/z + cv, fu (x - b)/z + cu, fv y/z + cv]
//          = [u_l v_l u_r v_r],
//   dg/dp_c = (1/z) [[fu, 0, -fu x/z], [0, fv, -fv y/z],
//                    [fu, 0, -fu (x - b)/z], [0, fv, -fv y/z]].
// Triangulation, the thesis's h(y) before the extrinsics: with disparity
// d = u_l - u_r > 0, s = b/d and v = (v_l + v_r)/2,
//   p_c = s [u_l - cu, (fu/fv)(v - cv), fu],
// so Triangulate(Project(p_c)) = p_c. The thesis's h uses v_l alone; the mean
// uses both rows (it is the least-squares v for equal v_l, v_r variances)
// and Project(Triangulate(y)) = y whenever v_l = v_r. Its Jacobian, with
// q = [x y z] = Triangulate(y):
//   dq/du_l = [s, 0, 0] - q/d,  dq/du_r = q/d,
//   dq/dv_l = dq/dv_r = [0, s fu/(2 fv), 0].
#ifndef LIESLAM_MODELS_STEREO_CAMERA_H_
#define LIESLAM_MODELS_STEREO_CAMERA_H_

#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <cmath>

#include "lieslam/lie/se3.h"

namespace lieslam {

using Vector4d = Eigen::Matrix<double, 4, 1>;
template <typename Scalar>
using Vector4 = Eigen::Matrix<Scalar, 4, 1>;

// Points nearer than this (metres, along the optical axis) are treated as
// behind the camera: the projection is singular at z = 0 and Starry Night's
// landmarks are metres away.
constexpr double kMinStereoDepth = 1e-3;

struct StereoCamera {
  double fu = 1.0;
  double fv = 1.0;
  double cu = 0.0;
  double cv = 0.0;
  double baseline = 0.0;  // metres, the right camera at +baseline along x
  SE3d camera_in_vehicle;  // T_v_c, camera-to-vehicle (see above)

  // g(p_c) of (4.14); no depth check (Jet-capable, for autodiff twins).
  template <typename T>
  Vector4<T> Project(const Vector3<T>& p) const {
    const T inv_z = T(1.0) / p.z();
    const T v = T(fv) * p.y() * inv_z + T(cv);
    return Vector4<T>(T(fu) * p.x() * inv_z + T(cu), v,
                      T(fu) * (p.x() - T(baseline)) * inv_z + T(cu), v);
  }

  // dg/dp_c (4 x 3) at p.
  Eigen::Matrix<double, 4, 3> ProjectJacobian(const Eigen::Vector3d& p) const {
    const double inv_z = 1.0 / p.z();
    Eigen::Matrix<double, 4, 3> j;
    j << fu * inv_z, 0.0, -fu * p.x() * inv_z * inv_z,  //
        0.0, fv * inv_z, -fv * p.y() * inv_z * inv_z,   //
        fu * inv_z, 0.0, -fu * (p.x() - baseline) * inv_z * inv_z,  //
        0.0, fv * inv_z, -fv * p.y() * inv_z * inv_z;
    return j;
  }

  // The point in the camera frame seen at pixels [u_l v_l u_r v_r], and
  // (optionally) d point / d pixels (3 x 4). False, with nothing written, if
  // the disparity u_l - u_r is not positive (or not finite).
  bool Triangulate(const Vector4d& pixels, Eigen::Vector3d* point,
                   Eigen::Matrix<double, 3, 4>* jacobian = nullptr) const {
    const double disparity = pixels(0) - pixels(2);
    if (!(disparity > 0.0) || !std::isfinite(disparity)) return false;
    const double s = baseline / disparity;
    const double v = 0.5 * (pixels(1) + pixels(3));
    const Eigen::Vector3d q(s * (pixels(0) - cu), s * (fu / fv) * (v - cv),
                            s * fu);
    if (!q.allFinite()) return false;
    if (jacobian != nullptr) {
      const Eigen::Vector3d q_over_d = q / disparity;
      jacobian->col(0) = -q_over_d;
      jacobian->col(0).x() += s;
      jacobian->col(2) = q_over_d;
      jacobian->col(1) = Eigen::Vector3d(0.0, 0.5 * s * fu / fv, 0.0);
      jacobian->col(3) = jacobian->col(1);
    }
    *point = q;
    return true;
  }
};

// The thesis's pseudo-measurement map h(y) of Section 4.2.3: the landmark in
// the vehicle frame seen at pixels y, h(y) = T_v_c Triangulate(y), and
// (optionally) dh/dy = C_v_c dTriangulate/dy (3 x 4). False, with nothing
// written, if the pixels cannot be triangulated (non-positive disparity).
inline bool PseudoMeasurement(const StereoCamera& camera, const Vector4d& pixels,
                              Eigen::Vector3d* point_in_vehicle,
                              Eigen::Matrix<double, 3, 4>* jacobian = nullptr) {
  Eigen::Vector3d point_in_camera;
  Eigen::Matrix<double, 3, 4> J_pc_y;
  if (!camera.Triangulate(pixels, &point_in_camera, &J_pc_y)) return false;
  if (jacobian != nullptr) {
    *jacobian = camera.camera_in_vehicle.rotation() * J_pc_y;
  }
  *point_in_vehicle = camera.camera_in_vehicle.Act(point_in_camera);
  return true;
}

// A relative-landmark pseudo-measurement with its first-order covariance
// R_v = J diag(pixel_variances) J^T, J = dh/dy, and its upper square-root
// information S (S^T S = R_v^{-1}). Use it with SE3PointFactor (measurement
// point_in_vehicle, offset identity, sqrt_information), whose model
// y = T^{-1} p is the thesis's (4.18).
struct RelativeLandmarkMeasurement {
  Eigen::Vector3d point_in_vehicle;
  Eigen::Matrix3d covariance;
  Eigen::Matrix3d sqrt_information;
};

// False if the pixels cannot be triangulated (non-positive disparity) or the
// covariance is not positive definite (a non-positive variance).
inline bool RelativeLandmarkFromStereo(const StereoCamera& camera,
                                       const Vector4d& pixels,
                                       const Vector4d& pixel_variances,
                                       RelativeLandmarkMeasurement* out) {
  Eigen::Vector3d point_in_vehicle;
  Eigen::Matrix<double, 3, 4> J_pv_y;
  if (!PseudoMeasurement(camera, pixels, &point_in_vehicle, &J_pv_y)) return false;
  const Eigen::Matrix3d covariance =
      J_pv_y * pixel_variances.asDiagonal() * J_pv_y.transpose();
  const Eigen::LLT<Eigen::Matrix3d> information_llt(covariance.inverse());
  if (!(pixel_variances.array() > 0.0).all() ||
      information_llt.info() != Eigen::Success) {
    return false;
  }
  out->point_in_vehicle = point_in_vehicle;
  out->covariance = covariance;
  out->sqrt_information = information_llt.matrixU();
  return true;
}

}  // namespace lieslam

#endif  // LIESLAM_MODELS_STEREO_CAMERA_H_
