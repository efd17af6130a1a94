// libFuzzer target of the g2o reader (2D and 3D tags alike): any input must
// either read or throw InputError, with the strict options, with the
// acceptance of information whose blocks alone are positive definite, and
// with the lenient options; and whatever reads must write a file that reads
// back. Anything else (a
// crash, another exception, a sanitizer report, a leak) is a finding.
#include <cstddef>
#include <cstdint>
#include <sstream>
#include <string>
#include <vector>

#include "lieslam/io/g2o.h"
#include "lieslam/io/input_error.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  for (int mode = 0; mode < 3; ++mode) {
    const bool lenient = mode == 2;
    lieslam::G2oReadOptions options;
    options.ignore_unknown_tags = lenient;
    options.repair_information = lenient;
    options.accept_block_positive_definite = mode >= 1;
    std::vector<std::string> warnings;
    std::istringstream in(text);
    lieslam::G2oGraph graph;
    try {
      graph = lieslam::ReadG2o(in, "fuzz.g2o", options, &warnings);
    } catch (const lieslam::InputError&) {
      continue;
    }
    std::stringstream written;
    lieslam::WriteG2o(graph, written);
    lieslam::ReadG2o(written, "written.g2o", options, &warnings);
  }
  return 0;
}
