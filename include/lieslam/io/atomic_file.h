// Output files are never left half-written: AtomicFile writes to a temporary
// file in the destination's directory and renames it over the destination on
// Commit(); if it is destroyed without Commit() the temporary is removed.
#ifndef LIESLAM_IO_ATOMIC_FILE_H_
#define LIESLAM_IO_ATOMIC_FILE_H_

#include <fstream>
#include <string>

namespace lieslam {

class AtomicFile {
 public:
  // Throws std::runtime_error("PATH: cannot create ...") if the temporary
  // file cannot be opened.
  explicit AtomicFile(const std::string& path);
  ~AtomicFile();
  AtomicFile(const AtomicFile&) = delete;
  AtomicFile& operator=(const AtomicFile&) = delete;

  std::ostream& stream() { return stream_; }
  // Flushes, closes and renames; throws std::runtime_error on failure.
  void Commit();

 private:
  std::string path_;
  std::string temporary_path_;
  std::ofstream stream_;
  bool committed_ = false;
};

// A file that grows by whole records while a long run goes on (Monte Carlo
// rows): each Append() is one write(2) of its complete text on an O_APPEND
// descriptor, retried only for the unwritten rest, with no user-space
// buffer; so a SIGINT or SIGKILL between appends leaves only complete lines,
// and one during a write at most a partial last line, which the readers of
// such files drop.
class AppendFile {
 public:
  // Opens `path` (created if missing) for appending; throws
  // std::runtime_error("PATH: cannot open ...").
  explicit AppendFile(const std::string& path);
  ~AppendFile();
  AppendFile(const AppendFile&) = delete;
  AppendFile& operator=(const AppendFile&) = delete;

  // Throws std::runtime_error("PATH: write failed ...").
  void Append(const std::string& text);

 private:
  std::string path_;
  int descriptor_;
};

}  // namespace lieslam

#endif  // LIESLAM_IO_ATOMIC_FILE_H_
