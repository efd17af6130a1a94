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

}  // namespace lieslam

#endif  // LIESLAM_IO_ATOMIC_FILE_H_
