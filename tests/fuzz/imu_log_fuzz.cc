// libFuzzer target of the log reader's public entry point, so that every
// record type it learns is fuzzed too: any input must either read or throw
// InputError, and whatever reads must write a log that reads back. Anything
// else (a crash, another exception, a sanitizer report, a leak) is a finding.
#include <cstddef>
#include <cstdint>
#include <sstream>
#include <string>

#include "lieslam/imu/imu_log.h"
#include "lieslam/io/input_error.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  std::istringstream in(std::string(reinterpret_cast<const char*>(data), size));
  lieslam::imu::ImuDataset dataset;
  try {
    dataset = lieslam::imu::ReadImuLog(in, "fuzz.log");
  } catch (const lieslam::InputError&) {
    return 0;
  }
  std::stringstream written;
  lieslam::imu::WriteImuLog(dataset, written);
  lieslam::imu::ReadImuLog(written, "written.log");
  return 0;
}
