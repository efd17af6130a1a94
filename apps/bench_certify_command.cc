// lieslam bench-certify --g2o=A,B: the pgo --certify pipeline per file with
// the median time of each stage over --repeats runs
// (bench/certify_benchmark.h), as a Markdown table.
#include <gflags/gflags.h>

#include <cstdio>
#include <string>

#include "apps/certificate_flags.h"
#include "apps/command.h"
#include "apps/common_flags.h"
#include "bench/certify_benchmark.h"

DECLARE_string(g2o);
DECLARE_string(information);

namespace lieslam::app {
namespace {

int RunBenchCertifyCommand(int argc, char** /*argv*/) {
  if (argc != 1 || FLAGS_g2o.empty()) {
    std::fprintf(stderr, "usage: lieslam bench-certify --g2o=A,B [--repeats=R] "
                 "[--certify_solver=trust_region|lm] [--information=g2o|isotropic]\n");
    return kExitUsage;
  }
  const CertifyOptions certify = AsUsageErrors(CertifyOptionsFromFlags);
  if (FLAGS_information != "g2o" && FLAGS_information != "isotropic") {
    std::fprintf(stderr, "bench-certify: --information=g2o|isotropic\n");
    return kExitUsage;
  }
  const InformationWeights weights = FLAGS_information == "isotropic"
                                         ? InformationWeights::kIsotropic
                                         : InformationWeights::kFile;
  std::printf("%s\n", CertifyBenchmarkHeader().c_str());
  for (const std::string& path : CommaSeparated(FLAGS_g2o)) {
    std::printf("%s\n",
                CertifyBenchmarkLine(RunCertifyBenchmark(path, FLAGS_repeats, certify, weights))
                    .c_str());
    std::fflush(stdout);
  }
  return kExitSuccess;
}

}  // namespace
}  // namespace lieslam::app

LIESLAM_REGISTER_COMMAND_WITH_ERROR_PREFIX(
    kBenchCertify, "bench-certify",
    "the pgo --certify pipeline per g2o file: median time "
    "of each stage (--g2o=A,B, --repeats)",
    lieslam::app::RunBenchCertifyCommand, lieslam::app::ErrorPrefix::kNone);
