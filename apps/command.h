// Subcommands of the lieslam tool register themselves here, one file each, so
// that apps/main.cc never changes when a command is added.
#ifndef LIESLAM_APPS_COMMAND_H_
#define LIESLAM_APPS_COMMAND_H_

#include <string>
#include <vector>

namespace lieslam::app {

struct Command {
  std::string name;
  std::string summary;
  // Source file whose gflags belong to the command (for "CMD --help").
  std::string flags_file;
  // Runs after gflags parsed the command line; returns the exit status.
  int (*run)(int argc, char** argv);
};

std::vector<Command>& Commands();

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

}  // namespace lieslam::app

#define LIESLAM_REGISTER_COMMAND(identifier, name, summary, run) \
  static const ::lieslam::app::CommandRegistration identifier(   \
      ::lieslam::app::Command{name, summary, __FILE__, run})

#endif  // LIESLAM_APPS_COMMAND_H_
