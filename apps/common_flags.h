// Flags shared by several commands; each is defined once in common_flags.cc
// (gflags aborts on a second definition). Command-specific flags live in the
// command's own file.
#ifndef LIESLAM_APPS_COMMON_FLAGS_H_
#define LIESLAM_APPS_COMMON_FLAGS_H_

#include <gflags/gflags.h>

#include <initializer_list>
#include <string>

DECLARE_string(output);
DECLARE_string(perturbation);
DECLARE_string(solver);
DECLARE_int32(max_iterations);
DECLARE_int32(threads);
DECLARE_string(robust);
DECLARE_double(robust_width);
DECLARE_uint64(seed);
DECLARE_string(data);
DECLARE_string(init);

namespace lieslam::app {

// Throws std::invalid_argument("--NAME " + why) for the first of `names`
// given on the command line.
void RejectGivenFlags(std::initializer_list<const char*> names,
                      const std::string& why);

}  // namespace lieslam::app

#endif  // LIESLAM_APPS_COMMON_FLAGS_H_
