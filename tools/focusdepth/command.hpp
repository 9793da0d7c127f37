#pragma once
// The subcommand registry of the `focusdepth` tool. Each cmd_<name>.cpp registers itself with a static
// RegisterCommand object, so a new subcommand (e.g. dds_cmd_replay.cpp) is one new file and nothing else changes.
#include <string>
#include <vector>

#include "config/config_error.hpp"
#include "program/command_line.hpp"  // UsageError, CommandLine: every command parses its arguments with it

namespace focusdepth {

struct Command {
  std::string name;
  std::string summary;  // one line, for `focusdepth --help`
  std::string usage;    // full text, for `focusdepth <name> --help`
  int (*run)(const std::vector<std::string>& args);  // 0 ok; throws InputError on bad input
};

class CommandRegistry {
 public:
  static CommandRegistry& instance();
  void add(Command command);  // a second command of the same name is a programming error (throws logic_error)
  const Command* find(const std::string& name) const;
  std::vector<const Command*> all() const;  // sorted by name

 private:
  std::vector<Command> commands_;
};

struct RegisterCommand {
  explicit RegisterCommand(Command command) { CommandRegistry::instance().add(std::move(command)); }
};

// Runs one command: the standard options answered as everywhere (`--help`/`-h` prints its usage, exit 0;
// --log-level; program/standard_options.hpp); what it throws → "focusdepth <cmd>: <message>" on the log and the
// error's exit status (2 bad input, 3 device fault, 1 anything else; program/program_main.hpp).
int run_command(const Command& command, const std::vector<std::string>& args);

}  // namespace focusdepth
