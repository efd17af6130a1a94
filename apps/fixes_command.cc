// lieslam fixes DIR: draws aiding fixes from a recorded folder's ground truth
// (lieslam/imu/fix_file.h, DrawFixes) into a fix file, so that recorded IMU
// data can be solved with aiding its data set does not have.
#include <gflags/gflags.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "apps/command.h"
#include "apps/common_flags.h"
#include "lieslam/imu/asl_folder.h"
#include "lieslam/imu/fix_file.h"

DEFINE_string(kind, "position", "fixes: position | pose | relative");
DEFINE_double(rate, 10.0, "fixes: rate [Hz]");
DEFINE_double(sigma, 0.02, "fixes: position noise per axis [m]");
DEFINE_double(sigma_rotation, 0.01,
              "fixes: rotation noise per axis of pose and relative fixes [rad]");
DEFINE_string(outage, "",
              "fixes: T1:T2, no fixes in [T1, T2) seconds after the first "
              "ground-truth time");
DEFINE_string(lever_arm, "",
              "fixes: x,y,z [m], the antenna from the IMU in the body frame "
              "(position fixes)");

namespace lieslam::app {
namespace {

double ParseNumber(const std::string& flag, const std::string& text) {
  char* end = nullptr;
  const double value = std::strtod(text.c_str(), &end);
  if (text.empty() || *end != '\0' || !std::isfinite(value)) {
    throw std::invalid_argument("--" + flag + ": '" + text +
                                "' is not a finite number");
  }
  return value;
}

int RunFixesCommand(int argc, char** argv) {
  if (argc != 2 || FLAGS_output.empty()) {
    std::fprintf(stderr,
                 "usage: lieslam fixes DIR --output=FILE [--kind=position|pose|"
                 "relative] [--rate=HZ] [--sigma=M] [--sigma_rotation=RAD] "
                 "[--seed=S] [--outage=T1:T2] [--lever_arm=x,y,z]\n");
    return kExitUsage;
  }
  const imu::DrawFixOptions options = AsUsageErrors([] {
    imu::DrawFixOptions options;
    options.kind = imu::ParseFixKind(FLAGS_kind);
    options.rate_hz = FLAGS_rate;
    options.sigma = FLAGS_sigma;
    options.sigma_rotation = FLAGS_sigma_rotation;
    options.seed = FLAGS_seed;
    if (!FLAGS_outage.empty()) {
      const size_t colon = FLAGS_outage.find(':');
      if (colon == std::string::npos) {
        throw std::invalid_argument("--outage: expected T1:T2, got '" +
                                    FLAGS_outage + "'");
      }
      const double t1 = ParseNumber("outage", FLAGS_outage.substr(0, colon));
      const double t2 = ParseNumber("outage", FLAGS_outage.substr(colon + 1));
      if (!(t2 > t1)) throw std::invalid_argument("--outage: T2 must exceed T1");
      options.outage = std::make_pair(t1, t2);
    }
    if (!FLAGS_lever_arm.empty()) {
      const std::vector<std::string> parts = CommaSeparated(FLAGS_lever_arm);
      if (parts.size() != 3) {
        throw std::invalid_argument("--lever_arm: expected x,y,z, got '" +
                                    FLAGS_lever_arm + "'");
      }
      for (int i = 0; i < 3; ++i) {
        options.lever_arm(i) = ParseNumber("lever_arm", parts[i]);
      }
    }
    return options;
  });
  const imu::FixFile file = imu::DrawFixFile(argv[1], options, FLAGS_output);
  std::printf("fixes: %zu %s fixes drawn from the ground truth of %s (seed "
              "%llu) to %s; synthetic aiding\n",
              file.fixes.size(), imu::FixKindName(file.kind), argv[1],
              static_cast<unsigned long long>(options.seed), FLAGS_output.c_str());
  return kExitSuccess;
}

}  // namespace
}  // namespace lieslam::app

LIESLAM_REGISTER_COMMAND(kFixes, "fixes",
                         "draw position, pose or relative-pose fixes from a "
                         "recorded folder's ground truth (DIR --output=FILE)",
                         lieslam::app::RunFixesCommand);
