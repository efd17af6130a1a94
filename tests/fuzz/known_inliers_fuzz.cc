// libFuzzer target of the edge-list reader of `pgo --known_inliers=FILE`
// (ReadEdgeIndices), against a graph without edges, a small one and the
// largest edge count: any input must either read or throw InputError, and
// what reads must be edge indices of the graph, sorted and without repeats.
// Anything else (a crash, another exception, a sanitizer report, a leak) is
// a finding.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <limits>
#include <sstream>
#include <string>
#include <vector>

#include "lieslam/io/input_error.h"
#include "lieslam/pgo/gnc.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  for (const int num_edges : {0, 10, std::numeric_limits<int>::max()}) {
    std::istringstream in(text);
    std::vector<int> indices;
    try {
      indices = lieslam::ReadEdgeIndices(in, "fuzz.csv", num_edges);
    } catch (const lieslam::InputError&) {
      continue;
    }
    for (size_t i = 0; i < indices.size(); ++i) {
      if (indices[i] < 0 || indices[i] >= num_edges ||
          (i > 0 && indices[i] <= indices[i - 1])) {
        std::abort();
      }
    }
  }
  return 0;
}
