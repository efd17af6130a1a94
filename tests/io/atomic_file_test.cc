#include "lieslam/io/atomic_file.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>

namespace lieslam {
namespace {

std::string TemporaryDirectory() {
  char pattern[] = "/tmp/lieslam_atomic_XXXXXX";
  return mkdtemp(pattern);
}

TEST(AtomicFileTest, CommitWritesTheWholeFile) {
  const std::string dir = TemporaryDirectory();
  const std::string path = dir + "/out.txt";
  {
    AtomicFile file(path);
    file.stream() << "hello\n";
    EXPECT_FALSE(std::filesystem::exists(path));
    file.Commit();
  }
  std::ifstream in(path);
  std::string line;
  std::getline(in, line);
  EXPECT_EQ(line, "hello");
  EXPECT_EQ(std::distance(std::filesystem::directory_iterator(dir),
                          std::filesystem::directory_iterator()),
            1);
  std::filesystem::remove_all(dir);
}

TEST(AtomicFileTest, NoCommitLeavesNoFile) {
  const std::string dir = TemporaryDirectory();
  const std::string path = dir + "/out.txt";
  {
    AtomicFile file(path);
    file.stream() << "partial";
  }
  EXPECT_TRUE(std::filesystem::is_empty(dir));
  std::filesystem::remove_all(dir);
}

TEST(AtomicFileTest, UnwritableDirectoryThrowsWithThePath) {
  try {
    AtomicFile file("/nonexistent_dir_lieslam/out.txt");
    FAIL() << "expected an exception";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent_dir_lieslam/out.txt"),
              std::string::npos);
  }
}

}  // namespace
}  // namespace lieslam
