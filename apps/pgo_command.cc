// lieslam pgo INPUT.g2o: pose-graph optimization of a g2o file. Flag parsing
// only; the work is OptimizeG2o (include/lieslam/pgo/pose_graph.h).
#include <gflags/gflags.h>
#include <glog/logging.h>

#include <cstdio>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "apps/certificate_flags.h"
#include "apps/command.h"
#include "apps/common_flags.h"
#include "lieslam/io/input_error.h"
#include "lieslam/pgo/pose_graph.h"

DEFINE_string(trajectory, "", "also write the optimized poses to this file");
DEFINE_string(trajectory_format, "tum",
              "tum (id x y z qx qy qz qw) | kitti (3x4 [C t] row-major)");
DEFINE_string(information, "g2o",
              "g2o (match g2o's cost to second order) | lie (the file's "
              "matrix on lieslam's error, blocks reordered) | isotropic "
              "(the certificate's weights, SE-Sync's, from each edge's "
              "rotation and translation blocks, which alone need be positive "
              "definite: chi2 = 2 cost is the certificate's F to second "
              "order; --output keeps the file's matrices)");
DEFINE_bool(ignore_unknown_tags, false,
            "skip lines with unknown tags (warn once per tag)");
DEFINE_bool(repair_information, false,
            "clamp the eigenvalues of information matrices that are not "
            "positive definite");
DEFINE_bool(fix_each_component, false,
            "hold the lowest-id pose of every component not connected to the "
            "gauge constant");
DEFINE_bool(autodiff, false, "autodiff twins instead of analytic factors");
DEFINE_string(marginals, "",
              "write every vertex's marginal covariance at the solution to "
              "this CSV (one row per vertex, upper triangle)");
DEFINE_string(marginals_frame, "tangent",
              "frame of --marginals: tangent (of --perturbation) | physical "
              "(attitude about the body axes, position along the world axes)");

DEFINE_double(inlier_probability, 0.99,
              "inlier threshold of each edge: this quantile of the "
              "chi-squared distribution of its residual's dimension (GNC and "
              "--edge_report)");
DEFINE_string(known_inliers, "none",
              "edges GNC keeps at weight 1: none | odometry (between "
              "consecutive ids) | FILE (edge indices, 0-based, one per line)");
DEFINE_string(edge_report, "",
              "write each edge's chi2, threshold, weight and inlier flag at "
              "the solution to this CSV");
DEFINE_int32(gnc_inner_iterations, lieslam::GncOptions().inner_iterations,
             "Levenberg-Marquardt iterations of each of GNC's weighted solves");
DEFINE_int32(gnc_cg_iterations, lieslam::GncOptions().inner_cg_iterations,
             "conjugate-gradient iterations of each step of GNC's weighted "
             "solves (0: sparse Cholesky)");
DEFINE_bool(certify, false,
            "certify, round, refine: SE-Sync's staircase from the chordal "
            "start, its rounded poses refined under this objective (with "
            "--information=isotropic, the certificate's to second order) and "
            "compared with the solve from pgo's own start (exit 5 at the "
            "staircase's rank or time limit)");
DEFINE_bool(keep_rejected, false,
            "--output keeps the edges GNC rejected, as comments (default: "
            "left out)");

namespace lieslam::app {
namespace {

// The option flags; throws std::invalid_argument on a bad value.
PoseGraphOptions OptionsFromFlags(TrajectoryFormat* format) {
  PoseGraphOptions options;
  options.perturbation = PerturbationFromFlag();
  options.error = InvariantErrorFromFlag(options.error);
  options.solve = SolveOptionsFromFlags();
  if (std::optional<GncOptions> gnc =
          GncOptionsFromNames(FLAGS_robust, FLAGS_known_inliers)) {
    gnc->inner_iterations = FLAGS_gnc_inner_iterations;
    gnc->inner_cg_iterations = FLAGS_gnc_cg_iterations;
    options.gnc = gnc;
  } else {
    options.robust = RobustLossFromFlags();
    for (const char* flag : {"known_inliers", "keep_rejected"}) {
      if (FlagGiven(flag)) {
        throw std::invalid_argument(std::string("--") + flag +
                                    " needs --robust=gnc_tls or gnc_gm");
      }
    }
  }
  options.robust_width = FLAGS_robust_width;
  if (!(FLAGS_inlier_probability > 0 && FLAGS_inlier_probability < 1)) {
    BadFlag("inlier_probability", std::to_string(FLAGS_inlier_probability),
            "a probability in (0, 1)");
  }
  options.inlier_probability = FLAGS_inlier_probability;
  if (FlagGiven("init")) {
    options.initialization = ParseInitStrategy(FLAGS_init, kPoseGraphStarts);
  }
  if (FLAGS_information == "lie") {
    options.information = InformationSemantics::kLie;
  } else if (FLAGS_information == "isotropic") {
    options.weights = InformationWeights::kIsotropic;
  } else if (FLAGS_information != "g2o") {
    BadFlag("information", FLAGS_information, "g2o | lie | isotropic");
  }
  if (FLAGS_trajectory_format == "kitti") {
    *format = TrajectoryFormat::kKitti;
  } else if (FLAGS_trajectory_format != "tum") {
    BadFlag("trajectory_format", FLAGS_trajectory_format, "tum | kitti");
  }
  if (FLAGS_marginals_frame != "tangent" && FLAGS_marginals_frame != "physical") {
    BadFlag("marginals_frame", FLAGS_marginals_frame, "tangent | physical");
  }
  if (!FLAGS_marginals.empty()) {
    options.marginals = FLAGS_marginals_frame == "tangent"
                            ? MarginalsFrame::kTangent
                            : MarginalsFrame::kPhysical;
  } else if (FlagGiven("marginals_frame")) {
    throw std::invalid_argument("--marginals_frame needs --marginals=FILE");
  }
  options.autodiff = FLAGS_autodiff;
  options.fix_each_component = FLAGS_fix_each_component;
  // --v=1 asks for the per-iteration progress lines; the level is consumed
  // here so that Ceres's own VLOG(1) lines (allocation sizes, ordering) do
  // not drown them.
  options.progress = FLAGS_v >= 1;
  FLAGS_v = 0;
  options.read.ignore_unknown_tags = FLAGS_ignore_unknown_tags;
  options.read.repair_information = FLAGS_repair_information;
  // Only the isotropic weights are defined for a matrix whose blocks alone
  // are positive definite; pgo's objective with the file's matrix needs all
  // of it (with --certify too, which refines under that objective), so the
  // reader refuses such a file then, before any solve, naming the remedies.
  options.read.accept_block_positive_definite =
      options.weights == InformationWeights::kIsotropic;
  return options;
}

int RunPgoCommand(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: lieslam pgo INPUT.g2o [--flags]\n");
    return kExitUsage;
  }
  TrajectoryFormat format = TrajectoryFormat::kTum;
  PoseGraphOptions options;
  CertifyOptions certify;
  AsUsageErrors([&] {
    options = OptionsFromFlags(&format);
    if (FLAGS_certify) {
      certify = CertifyOptionsFromFlags();
      if (options.gnc || options.robust != RobustLoss::kNone) {
        throw std::invalid_argument(
            "--certify is for the plain least-squares objective (no --robust)");
      }
    }
  });
  std::printf("input: %s\n", argv[1]);
  std::printf("factors: %s, perturbation %s, error %s, information %s\n",
              options.autodiff ? "autodiff" : "analytic",
              PerturbationName(options.perturbation),
              InvariantErrorName(options.error), FLAGS_information.c_str());
  if (options.gnc) {
    std::printf(
        "robust: graduated non-convexity, %s, inlier probability %g, "
        "known inliers %s (costs below are of the inliers' final solve)\n",
        FLAGS_robust.c_str(), options.inlier_probability,
        FLAGS_known_inliers.c_str());
  } else if (options.robust != RobustLoss::kNone) {
    std::printf(
        "robust loss: %s, width %g (costs below are robustified: chi2 = "
        "sum rho(r^2))\n",
        FLAGS_robust.c_str(), options.robust_width);
  }
  std::fflush(stdout);
  G2oGraph optimized;
  PoseGraphSummary summary;
  int certificate_status = kExitSuccess;
  if (FLAGS_certify) {
    std::vector<std::string> warnings;
    const G2oGraph graph = ReadG2o(argv[1], options.read, &warnings);
    // Before the staircase, which may take minutes.
    for (const std::string& warning : warnings) {
      std::printf("%s\n", warning.c_str());
    }
    std::fflush(stdout);
    const CertifiedPoseGraph certified =
        OptimizeG2oCertified(graph, options, certify, &optimized);
    summary = certified.refined;
    const CertificationResult& c = certified.certificate.staircase;
    std::printf("certified: %s\n",
                c.certified && c.relative_gap <= kOptimalRelativeGap ? "yes"
                                                                     : "no");
    PrintCertificate(IsotropicGraphFromG2o(graph, certify.rotations),
                     certified.certificate);
    std::printf("refinement under pgo's objective from the rounded poses: "
                "%.3f s\n",
                certified.refinement_seconds);
    if (certify.solve_from_pgo_start) {
      std::printf("pgo from its own start (%s): final cost %.17g, %s\n",
                  InitStrategyName(certified.from_pgo_start.initialization),
                  certified.from_pgo_start.solve.final_cost,
                  certified.same_optimum
                      ? "the same optimum"
                      : "a worse optimum than the certified start's");
    }
    certificate_status = CertificateExitStatus(c);
  } else {
    summary = OptimizeG2o(argv[1], options, &optimized);
  }
  for (const std::string& line : SummaryLines(summary)) {
    std::printf("%s\n", line.c_str());
  }
  const std::string status = ConvergenceLine(summary);
  if (!FLAGS_output.empty()) {
    WriteG2oFile(optimized, FLAGS_output, status,
                 options.gnc ? summary.edges : std::vector<EdgeOutcome>{},
                 FLAGS_keep_rejected);
  }
  if (!FLAGS_edge_report.empty()) {
    WriteEdgeReport(optimized, summary.edges, FLAGS_edge_report, status);
  }
  if (!FLAGS_trajectory.empty()) {
    WriteTrajectory(optimized, FLAGS_trajectory, format, status);
  }
  if (options.marginals && !summary.marginals_error.empty()) {
    std::fprintf(stderr, "lieslam pgo: %s; %s not written\n",
                 summary.marginals_error.c_str(), FLAGS_marginals.c_str());
    return kExitFailure;
  }
  if (options.marginals) {
    std::printf("marginal covariance of %zu vertices: %.6f s\n",
                summary.marginals.size(), summary.marginals_time);
    WriteVertexCovariances(summary.marginals, *options.marginals,
                           options.perturbation, FLAGS_marginals, status);
  }
  if (!summary.solve.converged) {
    std::fprintf(stderr, "lieslam pgo: not converged (%s)%s\n",
                 TerminationWithMessage(summary.solve).c_str(),
                 FLAGS_output.empty() && FLAGS_trajectory.empty()
                     ? ""
                     : "; the output holds the last estimate, marked "
                       "'converged: no'");
    return kExitNotConverged;
  }
  if (certificate_status != kExitSuccess) return certificate_status;
  return kExitSuccess;
}

}  // namespace
}  // namespace lieslam::app

LIESLAM_REGISTER_COMMAND_WITH_ERROR_PREFIX(
    kPgo, "pgo",
    "optimize a g2o pose graph (2D/3D poses, priors, "
    "landmarks)",
    lieslam::app::RunPgoCommand, lieslam::app::ErrorPrefix::kUsageOnly);
