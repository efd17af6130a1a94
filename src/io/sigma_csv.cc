#include "lieslam/io/sigma_csv.h"

#include <cstdio>
#include <ostream>
#include <stdexcept>
#include <string>

#include "lieslam/io/atomic_file.h"

namespace lieslam {

namespace {

void WriteSigmas(const std::string& path, const std::string& comment,
                 const std::string& header, const std::vector<double>& stamps,
                 const double* sigmas, size_t num_sigmas, int columns) {
  if (num_sigmas != stamps.size()) {
    throw std::invalid_argument(path + ": " + std::to_string(stamps.size()) +
                                " stamps for " + std::to_string(num_sigmas) +
                                " rows of sigmas");
  }
  AtomicFile file(path);
  std::ostream& out = file.stream();
  out << "# " << comment << "\n" << header << "\n";
  char buffer[32];
  for (size_t i = 0; i < stamps.size(); ++i) {
    std::snprintf(buffer, sizeof(buffer), "%.17g", stamps[i]);
    out << buffer;
    for (int a = 0; a < columns; ++a) {
      std::snprintf(buffer, sizeof(buffer), ",%.17g", sigmas[i * columns + a]);
      out << buffer;
    }
    out << "\n";
  }
  file.Commit();
}

}  // namespace

void WritePoseSigmas(const std::string& path, const std::vector<double>& stamps,
                     const std::vector<Eigen::Matrix<double, 6, 1>>& sigmas) {
  WriteSigmas(path,
              "marginal sigmas of the attitude error about the body axes (rad) "
              "and the position error along the world axes (m)",
              "t,attitude_x,attitude_y,attitude_z,position_x,position_y,"
              "position_z",
              stamps, sigmas.empty() ? nullptr : sigmas.front().data(),
              sigmas.size(), 6);
}

void WriteStateSigmas(const std::string& path,
                      const std::vector<double>& stamps,
                      const std::vector<Eigen::Matrix<double, 15, 1>>& sigmas) {
  WriteSigmas(path,
              "marginal sigmas of the attitude error about the body axes "
              "(rad), the velocity (m/s) and position (m) errors along the "
              "world axes, the gyro (rad/s) and accelerometer (m/s^2) biases",
              "t,attitude_x,attitude_y,attitude_z,velocity_x,velocity_y,"
              "velocity_z,position_x,position_y,position_z,gyro_bias_x,"
              "gyro_bias_y,gyro_bias_z,accel_bias_x,accel_bias_y,accel_bias_z",
              stamps, sigmas.empty() ? nullptr : sigmas.front().data(),
              sigmas.size(), 15);
}

}  // namespace lieslam
