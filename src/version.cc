#include "lieslam/version.h"

#include <ceres/version.h>

#include <Eigen/Core>
#include <sstream>

namespace lieslam {

std::string VersionString() {
  std::ostringstream s;
  s << "lieslam " << LIESLAM_VERSION << " (Ceres " << CERES_VERSION_STRING
    << ", Eigen " << EIGEN_WORLD_VERSION << "." << EIGEN_MAJOR_VERSION << "."
    << EIGEN_MINOR_VERSION << ")";
  return s.str();
}

}  // namespace lieslam
