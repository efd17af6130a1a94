// TUM trajectory text (as read by evo and the TUM RGB-D tools): one pose per
// line, "stamp x y z qx qy qz qw", the body-to-world pose with the position
// in the world frame, every number with 17 significant digits.
#ifndef LIESLAM_IO_TUM_H_
#define LIESLAM_IO_TUM_H_

#include <ostream>
#include <string>
#include <vector>

#include "lieslam/lie/se3.h"

namespace lieslam {

void WriteTumLine(std::ostream& out, double stamp, const SE3d& pose);

// Atomic (AtomicFile); stamps and poses of equal length. A non-empty
// `status` is written first as a comment line "# STATUS" (TUM readers skip
// '#' lines), e.g. "converged: no (NO_CONVERGENCE)".
void WriteTum(const std::string& path, const std::vector<double>& stamps,
              const std::vector<SE3d>& poses, const std::string& status = "");

}  // namespace lieslam

#endif  // LIESLAM_IO_TUM_H_
