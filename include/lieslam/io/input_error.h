// The one error type of every reader: its message is the one-line
// "FILE:LINE: what is wrong" that the command-line tool prints before exiting
// with a non-zero status.
#ifndef LIESLAM_IO_INPUT_ERROR_H_
#define LIESLAM_IO_INPUT_ERROR_H_

#include <stdexcept>
#include <string>

namespace lieslam {

class InputError : public std::runtime_error {
 public:
  // line <= 0 means the error concerns the whole file: "FILE: message".
  InputError(const std::string& file, int line, const std::string& message)
      : std::runtime_error(line > 0 ? file + ":" + std::to_string(line) + ": " +
                                          message
                                    : file + ": " + message),
        file_(file),
        line_(line) {}

  const std::string& file() const { return file_; }
  int line() const { return line_; }

 private:
  std::string file_;
  int line_;
};

}  // namespace lieslam

#endif  // LIESLAM_IO_INPUT_ERROR_H_
