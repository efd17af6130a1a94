// Aiding fixes with integer-nanosecond time stamps, one CSV per kind
// (docs/LOG_FORMAT.md, "Fix files"); the kind follows from the header:
//
//   position   t_ns,x,y,z, then sigma (m, per axis) or
//              cov_xx,cov_xy,cov_xz,cov_yy,cov_yz,cov_zz (m^2), and optionally
//              lever_x,lever_y,lever_z (m, body frame: the antenna or marker
//              from the IMU)
//   pose       t_ns,x,y,z,qw,qx,qy,qz,sigma_rotation,sigma_position
//              (rad, m; the noise on the right, in the body frame)
//   relative   t0_ns,t1_ns,x,y,z,qw,qx,qy,qz,sigma_rotation,sigma_position
//              (T_0^-1 T_1)
//
// Rows are in strictly increasing time (relative: t1, with t0 < t1). Every
// error is an InputError "FILE:LINE: what". DrawFixes makes such a file from
// a recording's ground truth, so that recorded IMU data can be tested with
// aiding its data set does not have.
#ifndef LIESLAM_IMU_FIX_FILE_H_
#define LIESLAM_IMU_FIX_FILE_H_

#include <cstdint>
#include <istream>
#include <optional>
#include <string>
#include <vector>

#include "lieslam/imu/asl_folder.h"
#include "lieslam/imu/dataset.h"

namespace lieslam::imu {

enum class FixKind { kPosition, kPose, kRelativePose };
const char* FixKindName(FixKind kind);
// "position" | "pose" | "relative"; std::invalid_argument otherwise.
FixKind ParseFixKind(const std::string& text);

// One row: its time stamps (first_stamp only for relative poses), the line
// it was read from, and the fix (state indices unset until the fixes are
// placed on a recording's states).
struct StampedFix {
  std::int64_t stamp = 0;        // ns; of relative poses the later time t1
  std::int64_t first_stamp = 0;  // ns; relative poses only (t0)
  int line = 0;
  PositionFix position;
  PoseFix pose;
  RelativePoseFix relative;
};

struct FixFile {
  std::string name;
  FixKind kind = FixKind::kPosition;
  // Position fixes: whether the file has lever-arm columns, and whether its
  // covariance is a full matrix (cov_* columns) rather than a sigma.
  bool lever_arm = false;
  bool full_covariance = false;
  std::vector<StampedFix> fixes;
};

FixFile ReadFixFile(std::istream& in, const std::string& name);
FixFile ReadFixFile(const std::string& path);
// Atomically (lieslam/io/atomic_file.h); doubles with 17 significant digits.
void WriteFixFile(const FixFile& file, const std::string& path);

struct DrawFixOptions {
  FixKind kind = FixKind::kPosition;
  double rate_hz = 10.0;
  double sigma = 0.02;           // m: position noise per axis
  double sigma_rotation = 0.01;  // rad: pose and relative-pose noise per axis
  std::uint64_t seed = 1;
  // Fixes left out in [outage_begin, outage_end) seconds after the first
  // ground-truth time.
  std::optional<std::pair<double, double>> outage;
  Eigen::Vector3d lever_arm = Eigen::Vector3d::Zero();
};

// Fixes at the ground-truth rows nearest each multiple of 1/rate after the
// first (the first row, then the first row at or after each later multiple),
// with noise N(0, sigma^2 I) (positions: on r + C l; poses: Z = T Exp(n));
// relative poses between consecutive drawn rows. Throws
// std::invalid_argument for options the ground truth cannot serve (a lever
// arm or a pose without attitude, a rate above the truth's).
FixFile DrawFixes(const GroundTruth& truth, const DrawFixOptions& options);

// `lieslam fixes`: reads the ASL folder, draws from its ground truth and
// writes the fix file to `output`; InputError for a bad folder,
// std::invalid_argument for one without a ground truth or for bad options.
FixFile DrawFixFile(const std::string& folder, const DrawFixOptions& options,
                    const std::string& output);

}  // namespace lieslam::imu

#endif  // LIESLAM_IMU_FIX_FILE_H_
