// libFuzzer target of the filters' log reader (model se3_landmarks of the
// log format, docs/LOG_FORMAT.md): any input must either read or throw
// InputError, and whatever reads must write a log that reads back and is
// written again byte for byte (the format's bit-exact round trip). Anything
// else (a crash, another exception, a sanitizer report, a leak) is a finding.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <sstream>
#include <string>

#include "lieslam/filter/filter_log.h"
#include "lieslam/io/input_error.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  std::istringstream in(text);
  lieslam::filter::FilterDataset dataset;
  try {
    dataset = lieslam::filter::ReadFilterLog(in, "fuzz.log");
  } catch (const lieslam::InputError&) {
    return 0;
  }
  std::stringstream written;
  lieslam::filter::WriteFilterLog(dataset, written);
  const std::string first = written.str();
  std::ostringstream rewritten;
  lieslam::filter::WriteFilterLog(
      lieslam::filter::ReadFilterLog(written, "written.log"), rewritten);
  if (rewritten.str() != first) std::abort();
  return 0;
}
