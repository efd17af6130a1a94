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

// A field of the input as it may appear in a one-line message: bytes outside
// printable ASCII become \xNN and fields longer than 40 bytes are cut with
// "...", so that binary garbage cannot break the line or flood the terminal.
inline std::string PrintableField(const std::string& field) {
  constexpr size_t kMaxShown = 40;
  static const char kHex[] = "0123456789abcdef";
  std::string shown;
  for (size_t i = 0; i < field.size() && i < kMaxShown; ++i) {
    const unsigned char c = static_cast<unsigned char>(field[i]);
    if (c >= 0x20 && c < 0x7f) {
      shown += static_cast<char>(c);
    } else {
      shown += {'\\', 'x', kHex[c >> 4], kHex[c & 15]};
    }
  }
  if (field.size() > kMaxShown) shown += "...";
  return shown;
}

}  // namespace lieslam

#endif  // LIESLAM_IO_INPUT_ERROR_H_
