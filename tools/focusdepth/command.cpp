#include "focusdepth/command.hpp"

#include <algorithm>
#include <stdexcept>

#include "program/program_main.hpp"
#include "program/standard_options.hpp"

namespace focusdepth {

CommandRegistry& CommandRegistry::instance() {
  static CommandRegistry registry;
  return registry;
}

void CommandRegistry::add(Command command) {
  if (find(command.name)) throw std::logic_error("focusdepth: command '" + command.name + "' registered twice");
  commands_.push_back(std::move(command));
}

const Command* CommandRegistry::find(const std::string& name) const {
  for (const auto& c : commands_)
    if (c.name == name) return &c;
  return nullptr;
}

std::vector<const Command*> CommandRegistry::all() const {
  std::vector<const Command*> out;
  for (const auto& c : commands_) out.push_back(&c);
  std::sort(out.begin(), out.end(), [](const Command* a, const Command* b) { return a->name < b->name; });
  return out;
}

int run_command(const Command& command, const std::vector<std::string>& args) {
  const std::string who = "focusdepth " + command.name;
  if (const auto code = answer_standard_options(who, args, command.usage)) return *code;
  return exit_status_reporting(who, [&] { return command.run(args); });
}

}  // namespace focusdepth
