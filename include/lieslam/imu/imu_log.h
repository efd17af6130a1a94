// Reading and writing IMU + landmark problems in the lieslam log format
// (docs/LOG_FORMAT.md): version 1, or version 2 or 3 with `model imu` (the
// same records), or version 4, which adds the optional `noise_density`
// record (Dataset::noise_density). Reading is strict: any malformed, missing,
// duplicated or out-of-order record throws InputError("FILE:LINE: ...").
// Writing goes through AtomicFile and prints every double with 17 significant
// digits, so that a written data set reads back bit for bit.
#ifndef LIESLAM_IMU_IMU_LOG_H_
#define LIESLAM_IMU_IMU_LOG_H_

#include <istream>
#include <ostream>
#include <string>

#include "lieslam/imu/dataset.h"
#include "lieslam/io/log.h"

namespace lieslam::imu {

// IMU logs are written as version 1, which every reader reads, unless the
// data set has noise densities: those need version 4 (with `model imu`).
constexpr int kImuLogWriteVersion = 1;
constexpr int kImuLogNoiseDensityVersion = 4;

// `name` is the file name used in error messages.
Dataset ReadImuLog(std::istream& in, const std::string& name);
Dataset ReadImuLog(const std::string& path);

void WriteImuLog(const Dataset& data, std::ostream& out);
// Atomic: the file appears complete or not at all.
void WriteImuLog(const Dataset& data, const std::string& path);

}  // namespace lieslam::imu

#endif  // LIESLAM_IMU_IMU_LOG_H_
