// Reading and writing gyro-velocity + stereo problems in the lieslam log
// format, version 2, model gyro_velocity (docs/LOG_FORMAT.md). Strict like
// the IMU reader (the same record machinery): any malformed, missing,
// duplicated or out-of-order record throws InputError("FILE:LINE: ...").
// Writing goes through AtomicFile with 17 significant digits, so that a
// written data set reads back bit for bit.
#ifndef LIESLAM_GYRO_VELOCITY_GYRO_VELOCITY_LOG_H_
#define LIESLAM_GYRO_VELOCITY_GYRO_VELOCITY_LOG_H_

#include <istream>
#include <ostream>
#include <string>

#include "lieslam/gyro_velocity/dataset.h"

namespace lieslam::gyro_velocity {

// `name` is the file name used in error messages.
Dataset ReadGyroVelocityLog(std::istream& in, const std::string& name);
Dataset ReadGyroVelocityLog(const std::string& path);

void WriteGyroVelocityLog(const Dataset& data, std::ostream& out);
// Atomic: the file appears complete or not at all.
void WriteGyroVelocityLog(const Dataset& data, const std::string& path);

}  // namespace lieslam::gyro_velocity

#endif  // LIESLAM_GYRO_VELOCITY_GYRO_VELOCITY_LOG_H_
