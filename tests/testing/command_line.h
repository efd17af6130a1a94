// Runs the lieslam binary (path in $LIESLAM_BINARY, set by tests/CMakeLists)
// in a shell and captures its exit status, stdout and stderr; and makes
// per-test temporary directories for fixtures and outputs.
#ifndef LIESLAM_TESTS_TESTING_COMMAND_LINE_H_
#define LIESLAM_TESTS_TESTING_COMMAND_LINE_H_

#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>

namespace lieslam::testing {

inline std::string ReadText(const std::string& path) {
  std::ifstream file(path);
  std::stringstream text;
  text << file.rdbuf();
  return text.str();
}

inline void WriteText(const std::string& path, const std::string& text) {
  std::ofstream(path) << text;
}

inline bool FileExists(const std::string& path) {
  return ::access(path.c_str(), F_OK) == 0;
}

// A fresh directory under the test temporary directory, named after the
// running test.
inline std::string MakeTestDirectory() {
  const ::testing::TestInfo* info =
      ::testing::UnitTest::GetInstance()->current_test_info();
  std::string name = std::string(info->test_suite_name()) + "." + info->name();
  for (char& c : name) {
    if (c == '/') c = '_';
  }
  std::string pattern = ::testing::TempDir() + "lieslam_" + name + "_XXXXXX";
  if (::mkdtemp(pattern.data()) == nullptr) {
    throw std::runtime_error("mkdtemp failed for " + pattern);
  }
  return pattern;
}

struct CommandResult {
  int exit_status = -1;
  std::string out;
  std::string err;
};

// Runs "$LIESLAM_BINARY ARGS" with stdout and stderr captured in `directory`.
inline CommandResult RunLieslam(const std::string& args,
                                const std::string& directory) {
  const char* binary = std::getenv("LIESLAM_BINARY");
  if (binary == nullptr) throw std::runtime_error("LIESLAM_BINARY not set");
  const std::string out = directory + "/stdout.txt";
  const std::string err = directory + "/stderr.txt";
  const std::string command =
      std::string(binary) + " " + args + " >" + out + " 2>" + err;
  const int status = std::system(command.c_str());
  CommandResult result;
  result.exit_status = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  result.out = ReadText(out);
  result.err = ReadText(err);
  return result;
}

}  // namespace lieslam::testing

#endif  // LIESLAM_TESTS_TESTING_COMMAND_LINE_H_
