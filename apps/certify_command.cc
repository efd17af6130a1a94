// lieslam certify FILE: is this graph's solution globally optimal, and how
// far from it is it? The certified bound F_SDP of the graph (the staircase
// from its chordal start, lieslam/pgo/certification.h) against F of the
// file's own vertices, under SE-Sync's isotropic objective.
#include <gflags/gflags.h>

#include <cstdio>
#include <stdexcept>
#include <string>
#include <vector>

#include "apps/certificate_flags.h"
#include "apps/command.h"
#include "lieslam/io/g2o.h"

namespace lieslam::app {
namespace {

int RunCertifyCommand(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: lieslam certify INPUT.g2o [--flags]\n");
    return kExitUsage;
  }
  const CertifyOptions options = AsUsageErrors(CertifyOptionsFromFlags);
  // The certificate uses only the information's rotation and translation
  // blocks: a matrix that is not positive definite for want of a smaller
  // coupling between them is counted, not refused.
  G2oReadOptions read;
  read.accept_block_positive_definite = true;
  std::vector<std::string> warnings;
  const G2oGraph g2o = ReadG2o(argv[1], read, &warnings);
  if (!g2o.has_vertex_lines) {
    throw std::invalid_argument(std::string(argv[1]) +
                                ": no VERTEX lines: nothing to certify");
  }
  const IsotropicGraph graph = IsotropicGraphFromG2o(g2o, options.rotations);
  std::printf("input: %s\n", argv[1]);
  for (const std::string& warning : warnings) {
    std::printf("%s\n", warning.c_str());
  }
  std::fflush(stdout);
  const VertexCertificate certificate = CertifyVertices(graph, options);
  std::printf("certified: %s\n", certificate.vertices_optimal ? "yes" : "no");
  PrintCertificate(graph, certificate);
  std::printf("file's vertices: F %.16g, relative gap to F_SDP %.6e: %s\n",
              certificate.f_vertices, certificate.vertices_gap,
              certificate.vertices_optimal
                  ? "globally optimal"
                  : (certificate.staircase.certified
                         ? "not globally optimal"
                         : "not decided (no certified bound)"));
  if (!certificate.staircase.certified) {
    return CertificateExitStatus(certificate.staircase);
  }
  return certificate.vertices_optimal ? kExitSuccess : kExitNotCertified;
}

}  // namespace
}  // namespace lieslam::app

LIESLAM_REGISTER_COMMAND_WITH_ERROR_PREFIX(
    kCertify, "certify",
    "certify a g2o file's vertices as the global optimum "
    "of SE-Sync's isotropic objective (exit 0 yes, 4 no, "
    "5 undecided at the rank or time limit)",
    lieslam::app::RunCertifyCommand, lieslam::app::ErrorPrefix::kUsageOnly);
