// Reading and writing IMU + landmark problems in the lieslam log format,
// version 1 (docs/LOG_FORMAT.md). Reading is strict: any malformed, missing,
// duplicated or out-of-order record throws InputError("FILE:LINE: ...").
// Writing goes through AtomicFile and prints every double with 17 significant
// digits, so that a written data set reads back bit for bit.
#ifndef LIESLAM_IMU_IMU_LOG_H_
#define LIESLAM_IMU_IMU_LOG_H_

#include <istream>
#include <ostream>
#include <string>

#include "lieslam/imu/dataset.h"

namespace lieslam::imu {

constexpr int kLogVersion = 1;

// `name` is the file name used in error messages.
ImuDataset ReadImuLog(std::istream& in, const std::string& name);
ImuDataset ReadImuLog(const std::string& path);

void WriteImuLog(const ImuDataset& data, std::ostream& out);
// Atomic: the file appears complete or not at all.
void WriteImuLog(const ImuDataset& data, const std::string& path);

}  // namespace lieslam::imu

#endif  // LIESLAM_IMU_IMU_LOG_H_
