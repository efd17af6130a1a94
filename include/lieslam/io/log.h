// What kind of problem a lieslam log holds (docs/LOG_FORMAT.md): its format
// version and model. Version 1 logs are IMU logs; from version 2 the second
// record names the model (version 3 adds se3_landmarks, the filters' model;
// version 4 the IMU noise densities, the `noise_density` record). The
// commands read this first to pick the model's reader.
#ifndef LIESLAM_IO_LOG_H_
#define LIESLAM_IO_LOG_H_

#include <string>

namespace lieslam {

enum class LogModel { kImu, kGyroVelocity, kSe3Landmarks };

const char* LogModelName(LogModel model);

struct LogHeader {
  int version = 2;
  LogModel model = LogModel::kImu;
};

// The newest version this reader understands.
constexpr int kLatestLogVersion = 4;

// Reads the header of the log at `path`; throws InputError
// ("FILE:LINE: ...") when it is missing, malformed or of another version.
LogHeader ReadLogHeader(const std::string& path);

}  // namespace lieslam

#endif  // LIESLAM_IO_LOG_H_
