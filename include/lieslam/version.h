#ifndef LIESLAM_VERSION_H_
#define LIESLAM_VERSION_H_

#include <string>

namespace lieslam {

// "lieslam X.Y.Z (Ceres A.B.C, Eigen D.E.F)".
std::string VersionString();

}  // namespace lieslam

#endif  // LIESLAM_VERSION_H_
