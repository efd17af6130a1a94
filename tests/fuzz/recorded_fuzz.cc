// libFuzzer target of the recorded-data readers (docs/LOG_FORMAT.md,
// "Recorded data" and "Fix files"): the first byte picks the reader (IMU CSV,
// ground truth of state, pose or position, sensor.yaml, fix file;
// tests/testing/recorded_readers.h), the rest is its input. Any input must
// either read or throw InputError; anything else (a crash, another exception,
// a sanitizer report, a leak, a hang) is a finding.
#include <cstddef>
#include <cstdint>
#include <string>

#include "lieslam/io/input_error.h"
#include "testing/recorded_readers.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  try {
    lieslam::testing::ReadSelectedRecording(
        std::string(reinterpret_cast<const char*>(data), size));
  } catch (const lieslam::InputError&) {
  }
  return 0;
}
