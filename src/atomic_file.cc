#include "lieslam/io/atomic_file.h"

#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <stdexcept>

namespace lieslam {

AtomicFile::AtomicFile(const std::string& path)
    : path_(path),
      temporary_path_(path + ".tmp." + std::to_string(::getpid())) {
  stream_.open(temporary_path_, std::ios::out | std::ios::trunc);
  if (!stream_) {
    throw std::runtime_error(path_ + ": cannot create output file (" +
                             std::strerror(errno) + ")");
  }
}

AtomicFile::~AtomicFile() {
  if (!committed_) {
    stream_.close();
    std::remove(temporary_path_.c_str());
  }
}

void AtomicFile::Commit() {
  stream_.flush();
  const bool written = static_cast<bool>(stream_);
  stream_.close();
  if (!written || stream_.fail()) {
    throw std::runtime_error(path_ + ": write failed");
  }
  if (std::rename(temporary_path_.c_str(), path_.c_str()) != 0) {
    throw std::runtime_error(path_ + ": cannot rename temporary file (" +
                             std::strerror(errno) + ")");
  }
  committed_ = true;
}

}  // namespace lieslam
