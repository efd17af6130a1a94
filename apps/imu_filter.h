// `lieslam filter --data=LOG` on an IMU log (apps/imu_filter.cc).
#ifndef LIESLAM_APPS_IMU_FILTER_H_
#define LIESLAM_APPS_IMU_FILTER_H_

#include "lieslam/imu/dataset.h"

namespace lieslam::app {

// Throws std::invalid_argument for flags of the other models (checked before
// the log is read).
void CheckImuFilterFlags();
// One pass of the IMU EKF-SLAM; prints the accuracy lines `slam` prints on
// IMU data and writes --output as `slam` does.
int RunImuFilter(const imu::Dataset& data);

}  // namespace lieslam::app

#endif  // LIESLAM_APPS_IMU_FILTER_H_
