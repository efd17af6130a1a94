#include "lieslam/io/g2o.h"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <charconv>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <limits>
#include <map>
#include <ostream>
#include <sstream>
#include <string>

#include "lieslam/io/input_error.h"
#include "src/io/g2o_layout.h"

namespace lieslam {

const char* G2oTag(G2oVertexType type) {
  switch (type) {
    case G2oVertexType::kSE2:
      return "VERTEX_SE2";
    case G2oVertexType::kSE3Quat:
      return "VERTEX_SE3:QUAT";
    case G2oVertexType::kXY:
      return "VERTEX_XY";
    case G2oVertexType::kTrackXYZ:
      return "VERTEX_TRACKXYZ";
  }
  return "";
}

const char* G2oTag(G2oEdgeType type) {
  switch (type) {
    case G2oEdgeType::kSE2:
      return "EDGE_SE2";
    case G2oEdgeType::kSE3Quat:
      return "EDGE_SE3:QUAT";
    case G2oEdgeType::kPriorSE2:
      return "EDGE_PRIOR_SE2";
    case G2oEdgeType::kSE3Prior:
      return "EDGE_SE3_PRIOR";
    case G2oEdgeType::kSE2XY:
      return "EDGE_SE2_XY";
    case G2oEdgeType::kSE3TrackXYZ:
      return "EDGE_SE3_TRACKXYZ";
  }
  return "";
}

bool IsPose(G2oVertexType type) {
  return type == G2oVertexType::kSE2 || type == G2oVertexType::kSE3Quat;
}

EdgeLayout LayoutOf(G2oEdgeType type) {
  using V = G2oVertexType;
  switch (type) {
    case G2oEdgeType::kSE2:
      return {2, false, 3, 3, {V::kSE2, V::kSE2}};
    case G2oEdgeType::kSE3Quat:
      return {2, false, 7, 6, {V::kSE3Quat, V::kSE3Quat}};
    case G2oEdgeType::kPriorSE2:
      return {1, false, 3, 3, {V::kSE2, V::kSE2}};
    case G2oEdgeType::kSE3Prior:
      return {1, true, 7, 6, {V::kSE3Quat, V::kSE3Quat}};
    case G2oEdgeType::kSE2XY:
      return {2, false, 2, 2, {V::kSE2, V::kXY}};
    case G2oEdgeType::kSE3TrackXYZ:
      return {2, true, 3, 3, {V::kSE3Quat, V::kTrackXYZ}};
  }
  return {};
}

namespace {

// A quaternion norm this close to 1 is unit to rounding.
constexpr double kRoundingNorm = 4 * std::numeric_limits<double>::epsilon();

// Number of estimate values of each vertex type.
int EstimateSize(G2oVertexType type) {
  switch (type) {
    case G2oVertexType::kSE2:
      return 3;
    case G2oVertexType::kSE3Quat:
      return 7;
    case G2oVertexType::kXY:
      return 2;
    case G2oVertexType::kTrackXYZ:
      return 3;
  }
  return 0;
}

int NumFields(const EdgeLayout& layout) {
  return layout.num_vertices + (layout.has_offset_id ? 1 : 0) +
         layout.measurement_size +
         layout.information_dim * (layout.information_dim + 1) / 2;
}

const std::map<std::string, G2oVertexType>& VertexTags() {
  static const auto* tags = new std::map<std::string, G2oVertexType>{
      {"VERTEX_SE2", G2oVertexType::kSE2},
      {"VERTEX_SE3:QUAT", G2oVertexType::kSE3Quat},
      {"VERTEX_XY", G2oVertexType::kXY},
      {"VERTEX_TRACKXYZ", G2oVertexType::kTrackXYZ}};
  return *tags;
}

const std::map<std::string, G2oEdgeType>& EdgeTags() {
  static const auto* tags = new std::map<std::string, G2oEdgeType>{
      {"EDGE_SE2", G2oEdgeType::kSE2},
      {"EDGE_SE3:QUAT", G2oEdgeType::kSE3Quat},
      {"EDGE_PRIOR_SE2", G2oEdgeType::kPriorSE2},
      {"EDGE_SE3_PRIOR", G2oEdgeType::kSE3Prior},
      {"EDGE_SE2_XY", G2oEdgeType::kSE2XY},
      {"EDGE_SE3_TRACKXYZ", G2oEdgeType::kSE3TrackXYZ}};
  return *tags;
}

// One line split into whitespace-separated fields, '#' to the end of the
// line being a comment.
std::vector<std::string> Fields(const std::string& line) {
  std::istringstream stream(line.substr(0, line.find('#')));
  std::vector<std::string> fields;
  std::string field;
  while (stream >> field) fields.push_back(field);
  return fields;
}

class LineParser {
 public:
  LineParser(const std::string& path, int line) : path_(path), line_(line) {}

  [[noreturn]] void Fail(const std::string& message) const {
    throw InputError(path_, line_, message);
  }

  int Int(const std::string& field) const {
    errno = 0;
    char* end = nullptr;
    const long value = std::strtol(field.c_str(), &end, 10);
    if (end == field.c_str() || *end != '\0') {
      Fail("expected an integer id, found '" + PrintableField(field) + "'");
    }
    if (errno == ERANGE || value < 0 || value > kMaxG2oId) {
      Fail("id '" + PrintableField(field) + "' out of range 0.." +
           std::to_string(kMaxG2oId));
    }
    return static_cast<int>(value);
  }

  double Double(const std::string& field) const {
    char* end = nullptr;
    const double value = std::strtod(field.c_str(), &end);
    if (end == field.c_str() || *end != '\0') {
      Fail("expected a number, found '" + PrintableField(field) + "'");
    }
    if (!std::isfinite(value)) {
      Fail("non-finite number '" + PrintableField(field) + "'");
    }
    return value;
  }

  Eigen::VectorXd Doubles(const std::vector<std::string>& fields, int first,
                          int count) const {
    Eigen::VectorXd values(count);
    for (int k = 0; k < count; ++k) values(k) = Double(fields[first + k]);
    return values;
  }

  // Renormalizes the quaternion x y z w at values[offset..offset+3];
  // returns its norm as read.
  double NormalizeQuaternion(Eigen::Ref<Eigen::VectorXd> values,
                             int offset) const {
    auto q = values.segment<4>(offset);
    const double norm = q.norm();
    if (!(std::abs(norm - 1.0) <= kQuaternionNormTolerance)) {
      char buffer[160];
      std::snprintf(buffer, sizeof(buffer),
                    "quaternion norm %.6g is not within %.0e of 1", norm,
                    kQuaternionNormTolerance);
      Fail(buffer);
    }
    // A quaternion written from normalized doubles reads back with a norm
    // within a few ulps of 1; dividing by it would change the last bits and
    // break exact round trips, so only norms beyond rounding are divided.
    if (std::abs(norm - 1.0) > kRoundingNorm) q /= norm;
    return norm;
  }

  void ExpectFields(const std::vector<std::string>& fields,
                    int expected) const {
    const int found = static_cast<int>(fields.size()) - 1;
    if (found != expected) {
      Fail(PrintableField(fields[0]) + " needs " + std::to_string(expected) +
           " fields after the tag, found " + std::to_string(found));
    }
  }

 private:
  const std::string& path_;
  int line_;
};

// The symmetric matrix whose upper triangle, row-major, is values[first..].
Eigen::MatrixXd FromUpperTriangle(const Eigen::VectorXd& values, int first,
                                  int dim) {
  Eigen::MatrixXd m(dim, dim);
  int k = first;
  for (int r = 0; r < dim; ++r) {
    for (int c = r; c < dim; ++c) {
      m(r, c) = values(k);
      m(c, r) = values(k);
      ++k;
    }
  }
  return m;
}

// Smallest eigenvalue allowed after repair, relative to the largest
// eigenvalue magnitude: a condition number of 1e9 keeps the Cholesky factor
// accurate to about 1e-7 relative in double precision.
constexpr double kRepairRelativeFloor = 1e-9;

// Projects onto the SPD matrices by clamping eigenvalues at the floor.
Eigen::MatrixXd ClampEigenvalues(const Eigen::MatrixXd& m) {
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> solver(m);
  const Eigen::VectorXd eigenvalues = solver.eigenvalues();
  const double largest = eigenvalues.cwiseAbs().maxCoeff();
  const double floor = kRepairRelativeFloor * (largest > 0 ? largest : 1.0);
  const Eigen::VectorXd clamped = eigenvalues.cwiseMax(floor);
  return solver.eigenvectors() * clamped.asDiagonal() *
         solver.eigenvectors().transpose();
}

bool IsPositiveDefinite(const Eigen::MatrixXd& m, double* min_eigenvalue) {
  *min_eigenvalue =
      Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(m, Eigen::EigenvaluesOnly)
          .eigenvalues()
          .minCoeff();
  return *min_eigenvalue > 0 && m.llt().info() == Eigen::Success;
}

std::string FormatShort(double value) {
  char buffer[32];
  std::snprintf(buffer, sizeof(buffer), "%.6g", value);
  return buffer;
}

// EDGE_SE2 and EDGE_SE3:QUAT: whether the information's rotation and
// translation blocks, all that SE-Sync's isotropic weights use, are positive
// definite (the test of the certificate's weights: a Cholesky factorization);
// false for the other edge types, which have no such pair.
bool BlocksPositiveDefinite(const G2oEdge& edge) {
  const Eigen::MatrixXd& m = edge.information;
  switch (edge.type) {
    case G2oEdgeType::kSE2:
      return m(2, 2) > 0 &&
             m.topLeftCorner(2, 2).llt().info() == Eigen::Success;
    case G2oEdgeType::kSE3Quat:
      return m.topLeftCorner(3, 3).llt().info() == Eigen::Success &&
             m.bottomRightCorner(3, 3).llt().info() == Eigen::Success;
    default:
      return false;
  }
}

// Edges whose information is not positive definite, in file order.
struct Indefinite {
  int count = 0;
  // Of those, how many have positive definite blocks (BlocksPositiveDefinite);
  // counted for the refused edges only.
  int with_definite_blocks = 0;
  const G2oEdge* first = nullptr;
  double first_min_eigenvalue = 0;

  void Add(const G2oEdge& edge, double min_eigenvalue) {
    if (count++ == 0) {
      first = &edge;
      first_min_eigenvalue = min_eigenvalue;
    }
  }
};

// The error at the first of `refused`; `accepting_blocks`: the edges with
// positive definite blocks were accepted, so the refused ones have none.
[[noreturn]] void FailIndefinite(const std::string& path,
                                 const Indefinite& refused, size_t num_edges,
                                 bool accepting_blocks) {
  std::string which;
  std::string remedy = "--repair_information clamps their eigenvalues";
  if (accepting_blocks) {
    which = " without positive definite rotation and translation blocks";
  } else if (refused.with_definite_blocks == refused.count) {
    which = ", all with positive definite rotation and translation blocks";
    remedy =
        "--information=isotropic takes SE-Sync's isotropic weights from "
        "those blocks alone; " +
        remedy;
  }
  throw InputError(path, refused.first->line,
                   "information matrix is not symmetric positive definite "
                   "(smallest eigenvalue " +
                       FormatShort(refused.first_min_eigenvalue) + "); " +
                       std::to_string(refused.count) + " of " +
                       std::to_string(num_edges) + " edges have such a matrix" +
                       which + " (" + remedy + ")");
}

// Information matrices must be symmetric positive definite (symmetric by
// construction from the upper triangle), unless `options` repair them or
// accept those with positive definite blocks; each of these is one warning.
void CheckInformation(const G2oReadOptions& options, G2oGraph* graph,
                      std::vector<std::string>* warnings) {
  Indefinite repaired, accepted, refused;
  for (G2oEdge& edge : graph->edges) {
    double min_eigenvalue;
    if (IsPositiveDefinite(edge.information, &min_eigenvalue)) continue;
    // Repairing first: a repaired graph is what every later step sees, the
    // certificate's weights included, as --repair_information promises.
    if (options.repair_information) {
      repaired.Add(edge, min_eigenvalue);
      edge.information = ClampEigenvalues(edge.information);
      continue;
    }
    const bool definite_blocks = BlocksPositiveDefinite(edge);
    if (options.accept_block_positive_definite && definite_blocks) {
      accepted.Add(edge, min_eigenvalue);
    } else {
      refused.Add(edge, min_eigenvalue);
      if (definite_blocks) ++refused.with_definite_blocks;
    }
  }
  const std::string& path = graph->path;
  const size_t num_edges = graph->edges.size();
  if (refused.count > 0) {
    FailIndefinite(path, refused, num_edges,
                   options.accept_block_positive_definite);
  }
  if (repaired.count > 0) {
    warnings->push_back(
        path + ": repaired " + std::to_string(repaired.count) + " of " +
        std::to_string(num_edges) +
        " information matrices that were not positive definite (eigenvalues "
        "clamped to 1e-9 of the largest)");
  }
  if (accepted.count > 0) {
    warnings->push_back(
        path + ": warning: " + std::to_string(accepted.count) + " of " +
        std::to_string(num_edges) +
        " edges have an information matrix that is not positive definite "
        "(the first at line " +
        std::to_string(accepted.first->line) +
        "); their rotation and translation blocks are, which is all "
        "SE-Sync's isotropic weights use");
  }
}

Eigen::VectorXd IdentityEstimate(G2oVertexType type) {
  Eigen::VectorXd estimate = Eigen::VectorXd::Zero(EstimateSize(type));
  if (type == G2oVertexType::kSE3Quat) estimate(6) = 1.0;
  return estimate;
}

}  // namespace

void RequirePositiveDefiniteInformation(const G2oGraph& graph) {
  Indefinite indefinite;
  for (const G2oEdge& edge : graph.edges) {
    double min_eigenvalue;
    if (IsPositiveDefinite(edge.information, &min_eigenvalue)) continue;
    indefinite.Add(edge, min_eigenvalue);
    if (BlocksPositiveDefinite(edge)) ++indefinite.with_definite_blocks;
  }
  if (indefinite.count > 0) {
    FailIndefinite(graph.path, indefinite, graph.edges.size(), false);
  }
}

G2oGraph ReadG2o(const std::string& path, const G2oReadOptions& options,
                 std::vector<std::string>* warnings) {
  std::ifstream file(path);
  if (!file) throw InputError(path, 0, "cannot open file");
  return ReadG2o(file, path, options, warnings);
}

G2oGraph ReadG2o(std::istream& file, const std::string& path,
                 const G2oReadOptions& options,
                 std::vector<std::string>* warnings) {
  G2oGraph graph;
  graph.path = path;
  std::map<int, size_t> vertex_index;
  std::map<int, size_t> offset_index;
  std::vector<std::pair<int, int>> fix_lines;  // (id, line)
  struct IgnoredTag {
    int first_line;
    int count;
  };
  std::vector<std::pair<std::string, IgnoredTag>> ignored;
  std::string text;
  int line_number = 0;
  while (std::getline(file, text)) {
    ++line_number;
    const std::vector<std::string> fields = Fields(text);
    if (fields.empty()) continue;
    const LineParser parser(path, line_number);
    const std::string& tag = fields[0];
    if (const auto v = VertexTags().find(tag); v != VertexTags().end()) {
      const G2oVertexType type = v->second;
      parser.ExpectFields(fields, 1 + EstimateSize(type));
      G2oVertex vertex{type, parser.Int(fields[1]),
                       parser.Doubles(fields, 2, EstimateSize(type)),
                       line_number};
      if (type == G2oVertexType::kSE3Quat) {
        parser.NormalizeQuaternion(vertex.estimate, 3);
      }
      const auto [it, inserted] =
          vertex_index.emplace(vertex.id, graph.vertices.size());
      if (!inserted) {
        parser.Fail("duplicate vertex id " + std::to_string(vertex.id) +
                    " (first defined at line " +
                    std::to_string(graph.vertices[it->second].line) + ")");
      }
      graph.vertices.push_back(std::move(vertex));
      graph.has_vertex_lines = true;
    } else if (const auto e = EdgeTags().find(tag); e != EdgeTags().end()) {
      const G2oEdgeType type = e->second;
      const EdgeLayout layout = LayoutOf(type);
      parser.ExpectFields(fields, NumFields(layout));
      G2oEdge edge;
      edge.type = type;
      edge.line = line_number;
      int next = 1;
      for (int k = 0; k < layout.num_vertices; ++k) {
        edge.vertices.push_back(parser.Int(fields[next++]));
      }
      if (layout.num_vertices == 2 && edge.vertices[0] == edge.vertices[1]) {
        parser.Fail("self-loop: " + tag + " joins vertex " +
                    std::to_string(edge.vertices[0]) + " to itself");
      }
      if (layout.has_offset_id) edge.offset_id = parser.Int(fields[next++]);
      edge.measurement = parser.Doubles(fields, next, layout.measurement_size);
      next += layout.measurement_size;
      if (layout.measurement_size == 7) {
        edge.quaternion_norm = parser.NormalizeQuaternion(edge.measurement, 3);
      }
      const int num_information =
          layout.information_dim * (layout.information_dim + 1) / 2;
      edge.information =
          FromUpperTriangle(parser.Doubles(fields, next, num_information), 0,
                            layout.information_dim);
      graph.edges.push_back(std::move(edge));
    } else if (tag == kParamsSE3OffsetTag) {
      parser.ExpectFields(fields, 8);
      G2oOffset offset{parser.Int(fields[1]), parser.Doubles(fields, 2, 7),
                       line_number};
      parser.NormalizeQuaternion(offset.offset, 3);
      if (!offset_index.emplace(offset.id, graph.offsets.size()).second) {
        parser.Fail("duplicate " + tag + " id " + std::to_string(offset.id));
      }
      graph.offsets.push_back(offset);
    } else if (tag == kFixTag) {
      if (fields.size() < 2) parser.Fail("FIX needs at least one vertex id");
      for (size_t k = 1; k < fields.size(); ++k) {
        fix_lines.emplace_back(parser.Int(fields[k]), line_number);
      }
    } else if (options.ignore_unknown_tags) {
      const std::string shown = PrintableField(tag);
      auto it = std::find_if(ignored.begin(), ignored.end(),
                             [&](const auto& p) { return p.first == shown; });
      if (it == ignored.end()) {
        ignored.push_back({shown, {line_number, 1}});
      } else {
        ++it->second.count;
      }
    } else {
      parser.Fail("unknown tag '" + PrintableField(tag) +
                  "' (--ignore_unknown_tags skips such lines)");
    }
  }
  for (const auto& [tag, info] : ignored) {
    warnings->push_back(path + ":" + std::to_string(info.first_line) +
                        ": warning: ignored " + std::to_string(info.count) +
                        " line(s) with unknown tag '" + tag + "'");
  }
  if (graph.vertices.empty() && graph.edges.empty()) {
    throw InputError(path, 0, "empty graph: no vertices and no edges");
  }

  // Vertices named only by edges (files without vertex lines) are created
  // with the type the edge implies; otherwise every edge must name defined
  // vertices of the right type.
  std::map<int, G2oVertexType> created;
  for (const G2oEdge& edge : graph.edges) {
    const LineParser parser(path, edge.line);
    const EdgeLayout layout = LayoutOf(edge.type);
    for (int k = 0; k < layout.num_vertices; ++k) {
      const int id = edge.vertices[k];
      const G2oVertexType wanted = layout.vertex_types[k];
      G2oVertexType found;
      if (graph.has_vertex_lines) {
        const auto it = vertex_index.find(id);
        if (it == vertex_index.end()) {
          parser.Fail(std::string(G2oTag(edge.type)) +
                      " refers to unknown vertex " + std::to_string(id));
        }
        found = graph.vertices[it->second].type;
      } else {
        found = created.emplace(id, wanted).first->second;
      }
      if (found != wanted) {
        parser.Fail(std::string(G2oTag(edge.type)) + " needs a " +
                    G2oTag(wanted) + " as vertex " + std::to_string(id) +
                    ", which is a " + G2oTag(found));
      }
    }
    if (layout.has_offset_id &&
        offset_index.find(edge.offset_id) == offset_index.end()) {
      parser.Fail(std::string(G2oTag(edge.type)) + " refers to unknown " +
                  kParamsSE3OffsetTag + " id " +
                  std::to_string(edge.offset_id));
    }
  }
  for (const auto& [id, type] : created) {
    graph.vertices.push_back({type, id, IdentityEstimate(type), 0});
    vertex_index.emplace(id, graph.vertices.size() - 1);
  }
  for (const auto& [id, line] : fix_lines) {
    if (vertex_index.find(id) == vertex_index.end()) {
      throw InputError(path, line,
                       "FIX refers to unknown vertex " + std::to_string(id));
    }
    graph.fixed.push_back(id);
  }

  CheckInformation(options, &graph, warnings);
  return graph;
}

}  // namespace lieslam
