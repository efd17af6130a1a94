// libFuzzer target of the recorded-data readers (docs/LOG_FORMAT.md,
// "Recorded data" and "Fix files"): the first byte picks the reader (IMU CSV,
// ground truth of state, pose or position, sensor.yaml, fix file), the rest is
// its input. Any input must either read or throw InputError; anything else (a
// crash, another exception, a sanitizer report, a leak, a hang) is a finding.
#include <cstddef>
#include <cstdint>
#include <sstream>
#include <string>

#include "lieslam/imu/asl_folder.h"
#include "lieslam/imu/fix_file.h"
#include "lieslam/io/input_error.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size == 0) return 0;
  const std::string text(reinterpret_cast<const char*>(data) + 1, size - 1);
  std::istringstream in(text);
  using namespace lieslam::imu;
  try {
    switch (data[0] % 6) {
      case 0: ReadImuCsv(in, "data.csv"); break;
      case 1: ReadGroundTruthCsv(in, "truth.csv", GroundTruthKind::kState); break;
      case 2: ReadGroundTruthCsv(in, "truth.csv", GroundTruthKind::kPose); break;
      case 3: ReadGroundTruthCsv(in, "truth.csv", GroundTruthKind::kPosition); break;
      case 4: ReadSensorYaml(in, "sensor.yaml"); break;
      default: ReadFixFile(in, "fixes.csv"); break;
    }
  } catch (const lieslam::InputError&) {
  }
  return 0;
}
