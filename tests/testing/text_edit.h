// Edits of log text for bad-input tests.
#ifndef LIESLAM_TESTS_TESTING_TEXT_EDIT_H_
#define LIESLAM_TESTS_TESTING_TEXT_EDIT_H_

#include <sstream>
#include <string>

namespace lieslam::testing {

// Replaces the first line starting with `record` by `replacement` (deletes
// it when `replacement` is empty).
inline std::string ReplaceFirstLine(const std::string& text,
                                    const std::string& record,
                                    const std::string& replacement) {
  std::istringstream in(text);
  std::ostringstream out;
  bool done = false;
  for (std::string line; std::getline(in, line);) {
    if (!done && line.rfind(record, 0) == 0) {
      done = true;
      if (!replacement.empty()) out << replacement << "\n";
      continue;
    }
    out << line << "\n";
  }
  return out.str();
}

}  // namespace lieslam::testing

#endif  // LIESLAM_TESTS_TESTING_TEXT_EDIT_H_
