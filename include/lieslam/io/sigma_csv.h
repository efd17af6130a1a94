// Marginal standard deviations of a trajectory's states as CSV: a comment
// line saying what the columns are, the header, then one row per state with
// every number to 17 significant digits. Poses: "t,attitude_x,attitude_y,
// attitude_z,position_x,position_y,position_z", attitude about the body axes
// (rad), position along the world axes (m), as the gyro-velocity PoseSigmas
// gives them; 15-DOF IMU states (imu::StateSigmas): attitude, velocity,
// position, gyro bias, accelerometer bias, three columns each.
#ifndef LIESLAM_IO_SIGMA_CSV_H_
#define LIESLAM_IO_SIGMA_CSV_H_

#include <string>
#include <vector>

#include <Eigen/Core>

namespace lieslam {

// Atomic (AtomicFile); throws std::invalid_argument unless stamps and sigmas
// have equal lengths.
void WritePoseSigmas(const std::string& path, const std::vector<double>& stamps,
                     const std::vector<Eigen::Matrix<double, 6, 1>>& sigmas);
void WriteStateSigmas(const std::string& path,
                      const std::vector<double>& stamps,
                      const std::vector<Eigen::Matrix<double, 15, 1>>& sigmas);

}  // namespace lieslam

#endif  // LIESLAM_IO_SIGMA_CSV_H_
