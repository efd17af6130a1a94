// Subcommands of the lieslam tool register themselves here, one file each, so
// that apps/main.cc never changes when a command is added.
//
// Errors: a command throws and does not catch to print. The dispatcher
// (apps/main.cc) prints what() as one stderr line, begun as the command's
// ErrorPrefix says, and exits kExitUsage for a UsageError, kExitFailure for
// any other std::exception (a reader's InputError, a failed write, a problem
// found singular). A std::invalid_argument is a failure unless the command
// throws a UsageError or reads its flags inside AsUsageErrors. The statuses
// no exception stands for (kExitNotConverged, kExitInterrupted, ...) the
// command returns.
#ifndef LIESLAM_APPS_COMMAND_H_
#define LIESLAM_APPS_COMMAND_H_

#include <stdexcept>
#include <string>
#include <vector>

namespace lieslam::app {

// A bad command line: a flag value, a missing flag, an argument count.
class UsageError : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

// Runs `read` (the part of a command that reads its flags, through parsers
// that throw std::invalid_argument on a bad value) and rethrows each
// std::invalid_argument as a UsageError.
template <class Read>
auto AsUsageErrors(Read&& read) -> decltype(read()) {
  try {
    return read();
  } catch (const std::invalid_argument& error) {
    throw UsageError(error.what());
  }
}

// How the dispatcher begins the stderr line of an error a command throws.
enum class ErrorPrefix {
  // "NAME: message".
  kCommand,
  // "lieslam NAME: message".
  kProgram,
  // "lieslam NAME: message" for a UsageError, the message alone otherwise
  // (a reader's message begins with its FILE:LINE).
  kUsageOnly,
  // The message alone.
  kNone,
};

struct Command {
  std::string name;
  std::string summary;
  // Source file whose gflags belong to the command (for "CMD --help").
  std::string flags_file;
  // Runs after gflags parsed the command line; returns the exit status.
  int (*run)(int argc, char** argv);
  ErrorPrefix error_prefix = ErrorPrefix::kCommand;
};

std::vector<Command>& Commands();

// A source file of flags that several commands use (besides
// apps/common_flags.cc), and the commands whose "--help" lists them.
struct SharedFlagFile {
  std::string file;
  std::vector<std::string> commands;
};

std::vector<SharedFlagFile>& SharedFlagFiles();

// Exit statuses of every command (README "Exit status").
constexpr int kExitSuccess = 0;
// Bad input (FILE:LINE: message), a problem found singular before solving,
// or a failed write.
constexpr int kExitFailure = 1;
// Bad command line: unknown command, flag value or argument count.
constexpr int kExitUsage = 2;
// The solver stopped before converging (iteration or time limit); the last
// estimate was written where an output was asked for, marked as such.
constexpr int kExitNotConverged = 3;
// `certify`: the file's vertices are not the certified global optimum
// (relative gap above kOptimalRelativeGap).
constexpr int kExitNotCertified = 4;
// `certify`, `pgo --certify`: the Riemannian staircase reached its rank or
// time limit without a certificate (the rounded estimate is still written).
constexpr int kExitCertificationLimit = 5;
// Stopped by SIGINT after writing what was complete (128 + SIGINT).
constexpr int kExitInterrupted = 130;

// The exit status of a finished solve: kExitSuccess, or kExitNotConverged
// after one stderr line "COMMAND: not converged (TERMINATION after N
// iterations)", followed by how the written output marks it when
// `output_mark` is given (e.g. "converged = 0").
int SolveExitStatus(const char* command, bool converged,
                    const std::string& termination, int iterations,
                    const std::string& output_mark);

struct CommandRegistration {
  explicit CommandRegistration(Command command) {
    Commands().push_back(std::move(command));
  }
};

struct SharedFlagRegistration {
  explicit SharedFlagRegistration(SharedFlagFile file) {
    SharedFlagFiles().push_back(std::move(file));
  }
};

}  // namespace lieslam::app

// In a file of shared flags: the commands whose --help lists them.
#define LIESLAM_REGISTER_SHARED_FLAGS(identifier, ...)          \
  static const ::lieslam::app::SharedFlagRegistration identifier( \
      ::lieslam::app::SharedFlagFile{__FILE__, {__VA_ARGS__}})

#define LIESLAM_REGISTER_COMMAND(identifier, name, summary, run) \
  LIESLAM_REGISTER_COMMAND_WITH_ERROR_PREFIX(                    \
      identifier, name, summary, run, ::lieslam::app::ErrorPrefix::kCommand)

#define LIESLAM_REGISTER_COMMAND_WITH_ERROR_PREFIX(identifier, name, summary, \
                                                   run, error_prefix)         \
  static const ::lieslam::app::CommandRegistration identifier(                \
      ::lieslam::app::Command{name, summary, __FILE__, run, error_prefix})

#endif  // LIESLAM_APPS_COMMAND_H_
