// libFuzzer target of the trials.csv reader of `montecarlo --resume` and
// `montecarlo-merge` (ReadTrialsCsv, docs/MONTE_CARLO.md): any input must
// either read or throw InputError, and whatever reads must write rows that
// read back and are written again byte for byte (what --resume and
// montecarlo-merge rely on). Anything else (a crash, another exception, a
// sanitizer report, a leak) is a finding.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <map>
#include <sstream>
#include <string>

#include "lieslam/io/input_error.h"
#include "studies/monte_carlo_rows.h"

namespace {

using Trials = std::map<lieslam::imu::TrialKey, lieslam::imu::TrialResult>;

// The trials as a trials.csv, in key order as a finished run writes them.
std::string Written(const Trials& trials) {
  std::string text = lieslam::imu::kTrialsHeader;
  for (const auto& [key, trial] : trials) {
    text += lieslam::imu::TrialRows(trial);
  }
  return text;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  std::istringstream in(text);
  Trials trials;
  try {
    trials = lieslam::imu::ReadTrialsCsv(in, "fuzz.csv");
  } catch (const lieslam::InputError&) {
    return 0;
  }
  const std::string written = Written(trials);
  std::istringstream back(written);
  if (Written(lieslam::imu::ReadTrialsCsv(back, "written.csv")) != written) {
    std::abort();
  }
  return 0;
}
