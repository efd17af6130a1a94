// lieslam: batch SLAM on matrix Lie groups. Dispatches to the subcommands
// registered in apps/*_command.cc.
#include <gflags/gflags.h>
#include <glog/logging.h>

#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <cstdint>
#include <cstring>
#include <exception>
#include <filesystem>
#include <iostream>
#include <string>
#include <system_error>
#include <vector>

#include "apps/command.h"
#include "lieslam/version.h"

namespace lieslam::app {

std::vector<Command>& Commands() {
  static std::vector<Command> commands;
  return commands;
}

std::vector<SharedFlagFile>& SharedFlagFiles() {
  static std::vector<SharedFlagFile> files;
  return files;
}

int SolveExitStatus(const char* command, bool converged,
                    const std::string& termination, int iterations,
                    const std::string& output_mark) {
  if (converged) return kExitSuccess;
  std::fprintf(stderr, "%s: not converged (%s after %d iterations)%s\n",
               command, termination.c_str(), iterations,
               output_mark.empty()
                   ? ""
                   : ("; --output holds the last estimate, " + output_mark)
                         .c_str());
  return kExitNotConverged;
}

namespace {

void PrintUsage() {
  std::cout << "Usage: lieslam COMMAND [--flags]\n"
               "       lieslam COMMAND --help   flags of one command\n"
               "       lieslam --version\n\nCommands:\n";
  std::vector<Command> commands = Commands();
  std::sort(commands.begin(), commands.end(),
            [](const Command& a, const Command& b) { return a.name < b.name; });
  for (const Command& c : commands) {
    std::cout << "  " << c.name
              << std::string(16 - std::min<size_t>(15, c.name.size()), ' ')
              << c.summary << "\n";
  }
}

bool EndsWith(const std::string& s, const std::string& suffix) {
  return s.size() >= suffix.size() &&
         s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}

void PrintCommandHelp(const Command& command) {
  std::cout << "Usage: lieslam " << command.name << " [--flags]\n"
            << command.summary << "\n\nFlags:\n";
  std::vector<gflags::CommandLineFlagInfo> flags;
  gflags::GetAllFlags(&flags);
  const auto print = [](const gflags::CommandLineFlagInfo& flag) {
    const char* quote = flag.type == "string" ? "\"" : "";
    std::cout << "  --" << flag.name << " (" << flag.description
              << ") default: " << quote << flag.default_value << quote << "\n";
  };
  const auto from = [](const gflags::CommandLineFlagInfo& flag,
                        const std::string& file) {
    return EndsWith(file, flag.filename) || EndsWith(flag.filename, file);
  };
  for (const gflags::CommandLineFlagInfo& flag : flags) {
    if (from(flag, command.flags_file)) print(flag);
  }
  for (const SharedFlagFile& shared : SharedFlagFiles()) {
    if (std::find(shared.commands.begin(), shared.commands.end(),
                  command.name) == shared.commands.end()) {
      continue;
    }
    for (const gflags::CommandLineFlagInfo& flag : flags) {
      if (from(flag, shared.file)) print(flag);
    }
  }
  std::cout << "\nShared flags (used where they apply):\n";
  for (const gflags::CommandLineFlagInfo& flag : flags) {
    if (EndsWith(flag.filename, "apps/common_flags.cc")) print(flag);
  }
}

// The start of the stderr line of an error `command` threw: a UsageError when
// `usage`, any other std::exception else.
std::string ErrorLinePrefix(const Command& command, bool usage) {
  switch (command.error_prefix) {
    case ErrorPrefix::kCommand:
      return command.name + ": ";
    case ErrorPrefix::kProgram:
      return "lieslam " + command.name + ": ";
    case ErrorPrefix::kUsageOnly:
      return usage ? "lieslam " + command.name + ": " : "";
    case ErrorPrefix::kNone:
      return "";
  }
  return "";
}

// The one error path of every command (apps/command.h, "Errors").
int RunCommand(const Command& command, int argc, char** argv) {
  try {
    return command.run(argc, argv);
  } catch (const UsageError& error) {
    std::fprintf(stderr, "%s%s\n", ErrorLinePrefix(command, true).c_str(),
                 error.what());
    return kExitUsage;
  } catch (const std::exception& error) {
    std::fprintf(stderr, "%s%s\n", ErrorLinePrefix(command, false).c_str(),
                 error.what());
    return kExitFailure;
  }
}

// A large pose graph touches tens of megabytes of fresh memory once, and on
// the 2-vCPU VMs lieslam is benchmarked on each 4 KB page fault is costly:
// glibc's malloc backed by transparent huge pages (the glibc.malloc.hugetlb=1
// tunable, glibc 2.35 and later; the kernel's THP mode "madvise" suffices)
// cuts sphere2500's whole-process time from 0.73 s to 0.58 s
// (docs/notebook/2026-12-13-pose-graph-performance.md, "Acceptance"). Tunables are read only at process
// start, so the program re-executes itself once with the tunable added to
// GLIBC_TUNABLES; LIESLAM_MALLOC_TUNED marks the second start, and if the
// re-execution fails the program simply runs as it is.
//
// The re-execution itself costs one more program start, about 6 ms (the
// shared libraries are mapped and relocated twice), which the page faults of
// a small input never repay: it is skipped when every argument that names
// something names a regular file and together they hold less than
// kHugePageMallocFromInputBytes. Measured whole-process, with and without it
// (docs/PERFORMANCE.md, "Process start"): MIT (121 KB) and smallGrid3D
// (101 KB) are 6 ms faster without, intel (308 KB) 13 ms faster with.
constexpr std::uintmax_t kHugePageMallocFromInputBytes = 200 * 1000;

// Whether the arguments (positional, or a flag's value after '=') name only
// regular files, at least one, of fewer than kHugePageMallocFromInputBytes
// bytes in all. A folder (a recording) or no file (a command that makes its
// own data, such as simulate or montecarlo) counts as large.
bool NamesOnlySmallFiles(int argc, char** argv) {
  std::uintmax_t bytes = 0;
  bool any_file = false;
  for (int i = 2; i < argc; ++i) {
    const char* argument = argv[i];
    if (argument[0] == '-') {
      argument = std::strchr(argument, '=');
      if (argument == nullptr) continue;
      ++argument;
    }
    std::error_code error;
    const std::filesystem::file_status status =
        std::filesystem::status(argument, error);
    if (error) continue;
    if (std::filesystem::is_directory(status)) return false;
    if (!std::filesystem::is_regular_file(status)) continue;
    const std::uintmax_t size = std::filesystem::file_size(argument, error);
    if (error) continue;
    bytes += size;
    any_file = true;
  }
  return any_file && bytes < kHugePageMallocFromInputBytes;
}

void ReexecuteWithHugePageMalloc(int argc, char** argv) {
  constexpr const char* kMarker = "LIESLAM_MALLOC_TUNED";
  if (std::getenv(kMarker) != nullptr) return;
  if (NamesOnlySmallFiles(argc, argv)) return;
  const char* tunables = std::getenv("GLIBC_TUNABLES");
  std::string value = "glibc.malloc.hugetlb=1";
  if (tunables != nullptr && *tunables != '\0') {
    if (std::strstr(tunables, "glibc.malloc.hugetlb") != nullptr) return;
    value = std::string(tunables) + ":" + value;
  }
  if (::setenv("GLIBC_TUNABLES", value.c_str(), 1) != 0 ||
      ::setenv(kMarker, "1", 1) != 0) {
    return;
  }
  ::execv("/proc/self/exe", argv);
}

}  // namespace
}  // namespace lieslam::app

int main(int argc, char** argv) {
  using lieslam::app::Command;
  using lieslam::app::Commands;
  lieslam::app::ReexecuteWithHugePageMalloc(argc, argv);
  if (argc < 2 || std::strcmp(argv[1], "--help") == 0 ||
      std::strcmp(argv[1], "-h") == 0 || std::strcmp(argv[1], "help") == 0) {
    lieslam::app::PrintUsage();
    return argc < 2 ? 1 : 0;
  }
  if (std::strcmp(argv[1], "--version") == 0) {
    std::cout << lieslam::VersionString() << "\n";
    return 0;
  }
  const std::string name = argv[1];
  const auto it =
      std::find_if(Commands().begin(), Commands().end(),
                   [&](const Command& c) { return c.name == name; });
  if (it == Commands().end()) {
    std::cerr << "lieslam: unknown command '" << name
              << "' (see lieslam --help)\n";
    return 2;
  }
  for (int i = 2; i < argc; ++i) {
    if (std::strcmp(argv[i], "--help") == 0 ||
        std::strcmp(argv[i], "-h") == 0) {
      lieslam::app::PrintCommandHelp(*it);
      return 0;
    }
  }
  // The command sees "lieslam-CMD" as its program name and its own flags.
  std::string program = "lieslam " + name;
  std::vector<char*> args = {program.data()};
  for (int i = 2; i < argc; ++i) args.push_back(argv[i]);
  int command_argc = static_cast<int>(args.size());
  char** command_argv = args.data();
  gflags::SetVersionString(lieslam::VersionString());
  gflags::ParseCommandLineFlags(&command_argc, &command_argv, true);
  FLAGS_logtostderr = true;
  google::InitGoogleLogging(argv[0]);
  return lieslam::app::RunCommand(*it, command_argc, command_argv);
}
