// Wrong loop closures injected into a g2o pose graph, for robustness
// benchmarks (`lieslam corrupt`), among the loop closures of
// lieslam/pgo/pose_graph.h.
//
// An outlier is a relative pose drawn with a uniformly random rotation
// (SO(2): angle uniform in [-pi, pi); SO(3): a normalized 4D Gaussian, the
// uniform (Haar) distribution) and a translation uniform in [-s_k, s_k] along
// each axis k, s_k the extent of the graph's pose positions along that axis
// (the file's vertices, or chordal estimates for a file without them), with
// the information of a loop closure of the file drawn uniformly.
//  - kAdd: round(fraction x loop closures) new edges, appended, between pose
//    pairs drawn uniformly among the poses of the drawn loop closure's kind,
//    neither the same pose nor consecutive ids;
//  - kReplace: as many existing loop closures, drawn without repetition,
//    get a drawn measurement in place of theirs (ids and information kept).
// Deterministic for a seed (std::mt19937_64 and libstdc++'s distributions).
#ifndef LIESLAM_PGO_CORRUPT_H_
#define LIESLAM_PGO_CORRUPT_H_

#include <cstdint>
#include <string>
#include <vector>

#include "lieslam/io/g2o.h"
#include "lieslam/pgo/pose_graph.h"

namespace lieslam {

enum class CorruptionMode { kAdd, kReplace };

// "add" | "replace"; throws std::invalid_argument otherwise.
CorruptionMode ParseCorruptionMode(const std::string& name);
const char* CorruptionModeName(CorruptionMode mode);

struct CorruptionOptions {
  // Outliers as a fraction of the file's loop closures, in [0, 1).
  double fraction = 0.1;
  std::uint64_t seed = 1;
  CorruptionMode mode = CorruptionMode::kAdd;
};

struct Corruption {
  G2oGraph graph;
  // Indices into graph.edges of the outliers, ascending.
  std::vector<int> outliers;
  int loop_closures = 0;  // in the input
};

// Throws std::invalid_argument, in words, unless 0 <= fraction < 1.
void CheckOutlierFraction(double fraction);

// Throws std::invalid_argument for a fraction outside [0, 1) and
// InputError ("FILE: no loop closures ...") for a graph without loop
// closures.
Corruption CorruptLoopClosures(const G2oGraph& graph,
                               const CorruptionOptions& options);

// The outlier list as CSV (atomically): a comment line with the options,
// the header "index,from,to" and one row per outlier (its edge index in the
// written file's edge order, 0-based, and its vertex ids).
void WriteOutlierList(const Corruption& corruption,
                      const CorruptionOptions& options,
                      const std::string& path);

}  // namespace lieslam

#endif  // LIESLAM_PGO_CORRUPT_H_
