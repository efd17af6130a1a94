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
