#include "apps/certificate_flags.h"

#include <gflags/gflags.h>

#include <cstdio>
#include <stdexcept>
#include <string>

#include "apps/command.h"
#include "apps/common_flags.h"
#include "lieslam/lie/stiefel_manifold.h"

DEFINE_int32(rank, lieslam::CertifyOptions().initial_rank,
             "certify: first rank of the Riemannian staircase");
DEFINE_int32(max_rank, lieslam::CertifyOptions().max_rank,
             "certify: the staircase's last rank");
DEFINE_double(eta, lieslam::CertifyOptions().eta,
              "certify: certified when lambda_min(S) >= -eta");
DEFINE_string(certify_rotations, "unit",
              "certify: an SE3 edge's rotation from its quaternion: unit "
              "(renormalized) | raw (SE-Sync's matrix of the quaternion as "
              "written, to compare with SE-Sync's printed F)");
DEFINE_string(certify_solver, "trust_region",
              "certify: each rank's solver: trust_region (Riemannian, exact "
              "Hessian, truncated CG) | lm (Ceres's Levenberg-Marquardt on "
              "the lifted residuals, for comparison)");
DEFINE_double(certify_tolerance, lieslam::CertifyOptions().gradient_tolerance,
              "certify: the trust region stops a rank at ||grad f|| <= this "
              "times max(1, its starting ||grad f||)");
DEFINE_bool(certify_compare, false,
            "pgo --certify: also solve from pgo's own start and say whether "
            "both reach the same optimum (a second full solve)");
DEFINE_double(certify_seconds, lieslam::CertifyOptions().max_seconds,
              "certify: wall-time limit of the staircase (s)");

namespace lieslam::app {

CertifyOptions CertifyOptionsFromFlags() {
  CertifyOptions options;
  if (FLAGS_rank < 2 || FLAGS_max_rank < FLAGS_rank ||
      FLAGS_max_rank > kMaxStiefelRank) {
    throw std::invalid_argument("--rank and --max_rank need 2 <= rank <= "
                                "max_rank <= " +
                                std::to_string(kMaxStiefelRank));
  }
  if (!(FLAGS_eta > 0) || !(FLAGS_certify_seconds > 0) || !(FLAGS_certify_tolerance > 0)) {
    throw std::invalid_argument(
        "--eta, --certify_seconds and --certify_tolerance must be > 0");
  }
  if (FLAGS_threads < 1) BadFlag("threads", std::to_string(FLAGS_threads), ">= 1");
  options.initial_rank = FLAGS_rank;
  options.max_rank = FLAGS_max_rank;
  options.eta = FLAGS_eta;
  options.max_seconds = FLAGS_certify_seconds;
  options.threads = FLAGS_threads;
  options.solve_from_pgo_start = FLAGS_certify_compare;
  options.gradient_tolerance = FLAGS_certify_tolerance;
  if (FLAGS_certify_solver == "lm") {
    options.solver = StaircaseSolver::kLevenbergMarquardt;
  } else if (FLAGS_certify_solver != "trust_region") {
    BadFlag("certify_solver", FLAGS_certify_solver, "trust_region | lm");
  }
  if (FLAGS_certify_rotations == "raw") {
    options.rotations = MeasuredRotation::kRawQuaternion;
  } else if (FLAGS_certify_rotations != "unit") {
    BadFlag("certify_rotations", FLAGS_certify_rotations, "unit | raw");
  }
  return options;
}

void PrintCertificate(const IsotropicGraph& graph,
                      const VertexCertificate& certificate) {
  const CertificationResult& c = certificate.staircase;
  std::printf("certify: SE-Sync's isotropic objective F (no 1/2), %dD, %zu "
              "poses, %zu edges, rotations from %s quaternions\n",
              graph.dim, graph.vertex_of_pose.size(), graph.edges.size(),
              graph.rotations == MeasuredRotation::kRawQuaternion ? "raw"
                                                                  : "unit");
  if (graph.anisotropic_edges > 0) {
    std::printf("certify: warning: %d of %zu edges have information far from "
                "isotropic (condition number or rotation-translation coupling "
                "beyond %g); the certificate is for the isotropic objective, "
                "not for pgo's\n",
                graph.anisotropic_edges, graph.edges.size(), kAnisotropyLimit);
  }
  std::printf("bound: %s\n", c.certified ? "certified (lambda_min >= -eta)"
                                          : "not certified");
  if (c.hit_limit) {
    std::printf("certify: the staircase stopped at rank %d (its %s limit)\n",
                c.rank, c.rank >= FLAGS_max_rank ? "rank" : "time");
  }
  std::printf("lambda_min: %.6e (eta %g)\n", c.lambda_min, FLAGS_eta);
  std::printf("F: %.16g (rounded poses)\n", c.f_rounded);
  if (graph.rotations == MeasuredRotation::kRawQuaternion) {
    std::printf("F as SE-Sync prints it: %.16g (||R_i R_ij||^2 taken as d)\n",
                SeSyncPrintedObjective(graph, c.rounded));
  }
  std::printf("F_SDP: %.16g (lower bound)\n", c.f_sdp);
  std::printf("relative gap: %.6e\n", c.relative_gap);
  std::printf("rank: %d (%d increases from %d)\n", c.rank, c.rank_increases,
              c.rank - c.rank_increases);
  std::printf("staircase solver: %s, %d steps, %d CG iterations, %d "
              "factorizations\n",
              FLAGS_certify_solver.c_str(), c.iterations, c.cg_iterations,
              c.factorizations);
  std::printf("times: chordal %.3f s, staircase %.3f s, eigenvalue %.3f s, "
              "rounding %.3f s\n",
              certificate.chordal_seconds, c.staircase_seconds,
              c.eigenvalue_seconds, c.rounding_seconds);
}

int CertificateExitStatus(const CertificationResult& result) {
  return result.certified ? kExitSuccess : kExitCertificationLimit;
}

}  // namespace lieslam::app
LIESLAM_REGISTER_SHARED_FLAGS(kCertificateFlags, "certify", "pgo", "bench-certify");
