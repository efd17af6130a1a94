// The flags and printed lines shared by `lieslam certify` and
// `lieslam pgo --certify` (lieslam/pgo/certification.h).
#ifndef LIESLAM_APPS_CERTIFICATE_FLAGS_H_
#define LIESLAM_APPS_CERTIFICATE_FLAGS_H_

#include "lieslam/pgo/certification.h"

namespace lieslam::app {

// --rank, --max_rank, --eta, --certify_solver, --certify_rotations,
// --certify_compare, --certify_seconds, --threads; throws
// std::invalid_argument for bad values.
CertifyOptions CertifyOptionsFromFlags();

// The model line, the anisotropy warning, and the certificate: whether the
// bound is certified, lambda_min, F of the rounded poses, F_SDP, gap, rank,
// times. Each command prints its own "certified: yes|no" first.
void PrintCertificate(const IsotropicGraph& graph,
                      const VertexCertificate& certificate);

// The exit status of a certificate: kExitSuccess when certified,
// kExitCertificationLimit when the staircase hit its rank or time limit.
int CertificateExitStatus(const CertificationResult& result);

}  // namespace lieslam::app

#endif  // LIESLAM_APPS_CERTIFICATE_FLAGS_H_
