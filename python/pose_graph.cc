// Python bindings of the g2o pose-graph solve (lieslam/pgo/pose_graph.h):
// optimize_g2o takes the options of `lieslam pgo` as keyword arguments and
// returns the summary, the optimized vertices as numpy arrays (g2o's order
// of each vertex type) and the per-edge outcomes. The solve runs without the
// GIL and stops at Ctrl-C with KeyboardInterrupt.
#include <pybind11/eigen.h>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <optional>
#include <stdexcept>
#include <string>
#include <tuple>
#include <utility>
#include <vector>

#include "lieslam/pgo/certification.h"
#include "lieslam/pgo/gnc.h"
#include "lieslam/pgo/pose_graph.h"
#include "python/bindings.h"

namespace py = pybind11;

namespace lieslam::python {
namespace {

struct PoseGraphResult {
  PoseGraphSummary summary;
  G2oGraph graph;
  // With certify=True.
  std::optional<VertexCertificate> certificate;
  bool same_optimum = false;
};

PoseGraphResult OptimizeG2oFile(const std::string& path,
                                const std::string& perturbation,
                                const std::string& error,
                                const std::string& information,
                                const std::string& robust, double robust_width,
                                const std::optional<std::string>& init,
                                int max_iterations, int threads,
                                const std::string& known_inliers,
                                double inlier_probability, bool certify) {
  PoseGraphOptions options;
  options.perturbation =
      Choose<Perturbation>("perturbation", perturbation,
             {{"right", Perturbation::kRight}, {"left", Perturbation::kLeft}});
  options.error = Choose<InvariantError>("error", error,
                         {{"left", InvariantError::kLeft},
                          {"right", InvariantError::kRight}});
  std::tie(options.information, options.weights) =
      Choose<std::pair<InformationSemantics, InformationWeights>>(
          "information", information,
          {{"g2o", {InformationSemantics::kG2o, InformationWeights::kFile}},
           {"lie", {InformationSemantics::kLie, InformationWeights::kFile}},
           {"isotropic",
            {InformationSemantics::kG2o, InformationWeights::kIsotropic}}});
  // As `lieslam pgo`: only the isotropic weights are defined for a matrix
  // whose blocks alone are positive definite.
  options.read.accept_block_positive_definite =
      options.weights == InformationWeights::kIsotropic;
  options.gnc = GncOptionsFromNames(robust, known_inliers);
  if (!options.gnc) {
    options.robust = ParseRobustLoss(robust);
    if (known_inliers != "none") {
      throw std::invalid_argument("known_inliers needs robust='gnc_tls' or "
                                  "'gnc_gm'");
    }
  }
  if (!(robust_width > 0)) {
    throw std::invalid_argument("robust_width must be > 0");
  }
  options.robust_width = robust_width;
  if (!(inlier_probability > 0 && inlier_probability < 1)) {
    throw std::invalid_argument("inlier_probability must be in (0, 1)");
  }
  options.inlier_probability = inlier_probability;
  if (init) options.initialization = ParseInitStrategy(*init, kPoseGraphStarts);
  if (max_iterations < 0 || threads < 1) {
    throw std::invalid_argument(
        "max_iterations must be >= 0 and threads >= 1");
  }
  options.solve.max_iterations = max_iterations;
  options.solve.threads = threads;
  options.solve.should_stop = InterruptPoller();
  if (certify && (options.gnc || options.robust != RobustLoss::kNone)) {
    throw std::invalid_argument("certify is for the plain least-squares "
                                "objective (robust='none')");
  }
  return WithoutGil([&] {
    PoseGraphResult result;
    if (!certify) {
      result.summary = OptimizeG2o(path, options, &result.graph);
      return result;
    }
    std::vector<std::string> warnings;
    const G2oGraph graph = ReadG2o(path, options.read, &warnings);
    // same_optimum is part of the Python result: always compare.
    CertifyOptions certify;
    certify.solve_from_pgo_start = true;
    CertifiedPoseGraph certified =
        OptimizeG2oCertified(graph, options, certify, &result.graph);
    result.summary = certified.refined;
    result.summary.notes.insert(result.summary.notes.begin(), warnings.begin(),
                                warnings.end());
    result.certificate = certified.certificate;
    result.same_optimum = certified.same_optimum;
    return result;
  });
}

}  // namespace

void BindPoseGraph(py::module_& m) {
  py::class_<VertexCertificate>(
      m, "Certificate",
      "SE-Sync's certificate of a pose graph (lieslam/pgo/certification.h): "
      "F and the bound under the isotropic objective (no 1/2).")
      .def_property_readonly(
          "certified",
          [](const VertexCertificate& c) { return c.staircase.certified; },
          "lambda_min(S) >= -eta: F_SDP is the relaxation's optimum.")
      .def_property_readonly(
          "lambda_min",
          [](const VertexCertificate& c) { return c.staircase.lambda_min; })
      .def_property_readonly(
          "f", [](const VertexCertificate& c) { return c.staircase.f_rounded; },
          "F of the rounded poses.")
      .def_property_readonly(
          "f_sdp", [](const VertexCertificate& c) { return c.staircase.f_sdp; },
          "The lower bound tr(Lambda).")
      .def_property_readonly(
          "relative_gap",
          [](const VertexCertificate& c) { return c.staircase.relative_gap; })
      .def_property_readonly(
          "rank", [](const VertexCertificate& c) { return c.staircase.rank; })
      .def_readonly("f_vertices", &VertexCertificate::f_vertices,
                    "F of the file's own vertices.")
      .def_readonly("vertices_optimal", &VertexCertificate::vertices_optimal)
      .def("__repr__", [](const VertexCertificate& c) {
        return std::string("Certificate(certified=") +
               (c.staircase.certified ? "True" : "False") +
               ", f=" + std::to_string(c.staircase.f_rounded) +
               ", f_sdp=" + std::to_string(c.staircase.f_sdp) +
               ", rank=" + std::to_string(c.staircase.rank) + ")";
      });
  py::class_<PoseGraphResult>(m, "PoseGraphResult",
                              "The outcome of optimize_g2o.")
      .def_property_readonly(
          "initial_cost",
          [](const PoseGraphResult& r) { return r.summary.solve.initial_cost; },
          "0.5 sum r^2 at the start.")
      .def_property_readonly(
          "final_cost",
          [](const PoseGraphResult& r) { return r.summary.solve.final_cost; })
      .def_property_readonly(
          "iterations",
          [](const PoseGraphResult& r) { return r.summary.solve.iterations; })
      .def_property_readonly(
          "converged",
          [](const PoseGraphResult& r) { return r.summary.solve.converged; })
      .def_property_readonly(
          "termination",
          [](const PoseGraphResult& r) {
            return TerminationWithMessage(r.summary.solve);
          })
      .def_property_readonly(
          "solve_time",
          [](const PoseGraphResult& r) { return r.summary.solve.wall_time; },
          "Seconds, the solve (GNC: its last solve).")
      .def_property_readonly(
          "init_time",
          [](const PoseGraphResult& r) { return r.summary.init_time; })
      .def_property_readonly(
          "summary_lines",
          [](const PoseGraphResult& r) { return SummaryLines(r.summary); },
          "The lines `lieslam pgo` prints.")
      .def_property_readonly(
          "ids",
          [](const PoseGraphResult& r) {
            std::vector<int> ids;
            for (const G2oVertex& v : r.graph.vertices) ids.push_back(v.id);
            return ids;
          },
          "Vertex ids, in file order.")
      .def_property_readonly(
          "estimates",
          [](const PoseGraphResult& r) {
            std::vector<Eigen::VectorXd> estimates;
            for (const G2oVertex& v : r.graph.vertices) {
              estimates.push_back(v.estimate);
            }
            return estimates;
          },
          "Each vertex's estimate in g2o's order (SE2: x y theta; SE3: x y "
          "z qx qy qz qw; points: x y [z]).")
      .def_property_readonly(
          "edge_chi2",
          [](const PoseGraphResult& r) {
            std::vector<double> chi2;
            for (const EdgeOutcome& e : r.summary.edges) chi2.push_back(e.chi2);
            return chi2;
          },
          "|r|^2 of each edge at the solution.")
      .def_property_readonly(
          "edge_inlier",
          [](const PoseGraphResult& r) {
            std::vector<bool> inlier;
            for (const EdgeOutcome& e : r.summary.edges) {
              inlier.push_back(e.inlier);
            }
            return inlier;
          },
          "Each edge's inlier flag (GNC: kept).")
      .def_readonly("certificate", &PoseGraphResult::certificate,
                    "With certify=True: the certificate; None otherwise.")
      .def_readonly("same_optimum", &PoseGraphResult::same_optimum,
                    "With certify=True: whether the solve from pgo's own "
                    "start reaches the certified, refined optimum.")
      .def(
          "write_g2o",
          [](const PoseGraphResult& r, const std::string& path) {
            WriteG2oFile(r.graph, path, ConvergenceLine(r.summary),
                         r.summary.gnc ? r.summary.edges
                                       : std::vector<EdgeOutcome>{});
          },
          py::arg("path"),
          "Writes the optimized graph as `lieslam pgo --output` does.")
      .def("__repr__", [](const PoseGraphResult& r) {
        return "PoseGraphResult(vertices=" +
               std::to_string(r.summary.num_vertices) +
               ", edges=" + std::to_string(r.summary.num_edges) +
               ", final_cost=" + std::to_string(r.summary.solve.final_cost) +
               ", converged=" + (r.summary.solve.converged ? "True" : "False") +
               ")";
      });
  m.def("optimize_g2o", &OptimizeG2oFile, py::arg("path"), py::kw_only(),
        py::arg("perturbation") = "right", py::arg("error") = "left",
        py::arg("information") = "g2o", py::arg("robust") = "none",
        py::arg("robust_width") = 1.0, py::arg("init") = py::none(),
        py::arg("max_iterations") = 100, py::arg("threads") = 1,
        py::arg("known_inliers") = "none", py::arg("inlier_probability") = 0.99,
        py::arg("certify") = false,
        "Reads a g2o file and optimizes it with the options of `lieslam pgo` "
        "(robust: none | huber | cauchy | gnc_tls | gnc_gm; init: file | "
        "spanning_tree | chordal | compare; information: g2o | lie | "
        "isotropic; certify: as `pgo --certify`, the refined solve with its "
        "certificate). Raises lieslam.InputError for a "
        "bad file, ValueError for a bad option.");
}

}  // namespace lieslam::python
