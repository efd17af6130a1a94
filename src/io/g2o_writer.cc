// The g2o writer (lieslam/io/g2o.h): every number with the fewest digits
// that read back to the same double, so that a written graph reads back bit
// for bit.
#include <charconv>
#include <ostream>
#include <string>
#include <vector>

#include "lieslam/io/g2o.h"
#include "src/io/g2o_layout.h"

namespace lieslam {
namespace {

// Appends ' ' and the shortest decimal text that reads back as exactly
// `value` (std::to_chars): round trips are exact, as with %.17g, at a
// fraction of printf's cost on the hundreds of thousands of numbers of a
// large graph (docs/notebook/2026-12-13-pose-graph-performance.md, "Acceptance").
void AppendNumber(double value, std::string* text) {
  char buffer[32];
  buffer[0] = ' ';
  const std::to_chars_result end =
      std::to_chars(buffer + 1, buffer + sizeof(buffer), value);
  text->append(buffer, end.ptr);
}

}  // namespace

void WriteG2o(const G2oGraph& graph, std::ostream& out,
              const std::vector<bool>& commented) {
  // The whole text is built in memory and written at once: the per-value
  // cost of std::ostream insertion is most of a write otherwise.
  std::string text;
  const auto append_values = [&text](const auto& values) {
    for (int k = 0; k < values.size(); ++k) AppendNumber(values(k), &text);
  };
  const auto append_id = [&text](int id) {
    text += ' ';
    text += std::to_string(id);
  };
  for (const G2oOffset& offset : graph.offsets) {
    text += kParamsSE3OffsetTag;
    append_id(offset.id);
    append_values(offset.offset);
    text += '\n';
  }
  for (const G2oVertex& vertex : graph.vertices) {
    text += G2oTag(vertex.type);
    append_id(vertex.id);
    append_values(vertex.estimate);
    text += '\n';
  }
  for (const int id : graph.fixed) {
    text += kFixTag;
    append_id(id);
    text += '\n';
  }
  for (size_t e = 0; e < graph.edges.size(); ++e) {
    const G2oEdge& edge = graph.edges[e];
    if (!commented.empty() && commented[e]) text += "# ";
    text += G2oTag(edge.type);
    for (const int id : edge.vertices) append_id(id);
    if (LayoutOf(edge.type).has_offset_id) append_id(edge.offset_id);
    append_values(edge.measurement);
    const Eigen::Index dim = edge.information.rows();
    for (Eigen::Index r = 0; r < dim; ++r) {
      for (Eigen::Index c = r; c < dim; ++c) {
        AppendNumber(edge.information(r, c), &text);
      }
    }
    text += '\n';
  }
  out.write(text.data(), static_cast<std::streamsize>(text.size()));
}

}  // namespace lieslam
