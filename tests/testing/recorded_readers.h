// The dispatch of the recorded-data fuzz target (tests/fuzz/recorded_fuzz.cc)
// and of the test that replays its seeds and hostile corpus: the first byte
// of an input picks the reader, the rest is that reader's input.
#ifndef LIESLAM_TESTS_TESTING_RECORDED_READERS_H_
#define LIESLAM_TESTS_TESTING_RECORDED_READERS_H_

#include <sstream>
#include <string>

#include "lieslam/imu/asl_folder.h"
#include "lieslam/imu/fix_file.h"

namespace lieslam::testing {

// Throws what the picked reader throws; nothing for an empty input.
inline void ReadSelectedRecording(const std::string& bytes) {
  if (bytes.empty()) return;
  std::istringstream in(bytes.substr(1));
  using namespace lieslam::imu;
  switch (static_cast<unsigned char>(bytes[0]) % 6) {
    case 0: ReadImuCsv(in, "data.csv"); break;
    case 1: ReadGroundTruthCsv(in, "truth.csv", GroundTruthKind::kState); break;
    case 2: ReadGroundTruthCsv(in, "truth.csv", GroundTruthKind::kPose); break;
    case 3: ReadGroundTruthCsv(in, "truth.csv", GroundTruthKind::kPosition); break;
    case 4: ReadSensorYaml(in, "sensor.yaml"); break;
    default: ReadFixFile(in, "fixes.csv"); break;
  }
}

}  // namespace lieslam::testing

#endif  // LIESLAM_TESTS_TESTING_RECORDED_READERS_H_
