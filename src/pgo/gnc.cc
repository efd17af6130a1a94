#include "lieslam/pgo/gnc.h"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <fstream>

#include "lieslam/io/input_error.h"

namespace lieslam {

const char* GncSurrogateName(GncSurrogate surrogate) {
  return surrogate == GncSurrogate::kTruncatedLeastSquares ? "gnc_tls"
                                                           : "gnc_gm";
}

std::optional<GncOptions> GncOptionsFromNames(const std::string& robust,
                                              const std::string& known) {
  if (robust != "gnc_tls" && robust != "gnc_gm") return std::nullopt;
  GncOptions gnc;
  gnc.surrogate = robust == "gnc_tls" ? GncSurrogate::kTruncatedLeastSquares
                                      : GncSurrogate::kGemanMcClure;
  if (known == "odometry") {
    gnc.known = KnownInliers::kOdometry;
  } else if (known != "none") {
    gnc.known = KnownInliers::kList;
    gnc.known_edges_path = known;
  }
  return gnc;
}

double GncWeight(GncSurrogate surrogate, double chi2, double c2, double mu) {
  if (surrogate == GncSurrogate::kGemanMcClure) {
    const double ratio = mu * c2 / (chi2 + mu * c2);
    return ratio * ratio;
  }
  // The TLS weight is the minimizer over w in [0, 1] of w chi2 +
  // c2 mu (1 - w) / (mu + w): 1 below the inner bound, 0 above the outer
  // one, and the stationary point between them.
  if (chi2 <= mu / (mu + 1) * c2) return 1;
  if (chi2 >= (mu + 1) / mu * c2) return 0;
  return std::sqrt(c2 * mu * (mu + 1) / chi2) - mu;
}

double GncInitialMu(GncSurrogate surrogate, double max_ratio) {
  // Yang et al.'s starts: the surrogate is then close to the quadratic
  // over every residual of the start (TLS's mu -> 0 and GM's mu -> infinity
  // both give back least squares), so the first weighted solve is nearly
  // the convex one.
  return surrogate == GncSurrogate::kTruncatedLeastSquares
             ? 1 / (2 * max_ratio - 1)
             : 2 * max_ratio;
}

double GncNextMu(GncSurrogate surrogate, double mu, double step) {
  return surrogate == GncSurrogate::kTruncatedLeastSquares
             ? mu * step
             : std::max(1.0, mu / step);
}

std::vector<int> ReadEdgeIndices(std::istream& in, const std::string& name,
                                 int num_edges) {
  std::vector<int> indices;
  std::string line;
  int number = 0;
  while (std::getline(in, line)) {
    ++number;
    const size_t first = line.find_first_not_of(" \t\r");
    if (first == std::string::npos || line[first] == '#') continue;
    if (std::isalpha(static_cast<unsigned char>(line[first])) &&
        indices.empty()) {
      continue;  // a header such as "index,from,to"
    }
    const size_t end = line.find_first_of(", \t\r", first);
    const std::string field =
        line.substr(first, end == std::string::npos ? end : end - first);
    int index = 0;
    const auto [ptr, error] =
        std::from_chars(field.data(), field.data() + field.size(), index);
    if (error != std::errc() || ptr != field.data() + field.size()) {
      throw InputError(name, number,
                       "expected an edge index, got '" +
                           PrintableField(field) + "'");
    }
    if (index < 0 || index >= num_edges) {
      throw InputError(name, number,
                       "edge index " + field + " is outside the graph's " +
                           std::to_string(num_edges) + " edges (0-based)");
    }
    indices.push_back(index);
  }
  std::sort(indices.begin(), indices.end());
  indices.erase(std::unique(indices.begin(), indices.end()), indices.end());
  return indices;
}

std::vector<int> ReadEdgeIndices(const std::string& path, int num_edges) {
  std::ifstream in(path);
  if (!in) throw InputError(path, 0, "cannot open file");
  return ReadEdgeIndices(in, path, num_edges);
}

}  // namespace lieslam
