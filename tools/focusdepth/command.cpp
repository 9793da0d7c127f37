#include "command.hpp"

#include <algorithm>
#include <iostream>
#include <stdexcept>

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
  for (const auto& a : args)
    if (a == "--help" || a == "-h") {
      std::cout << command.usage << exit_status_help();
      return 0;
    }
  try {
    return command.run(args);
  } catch (const UsageError& e) {
    std::cerr << "focusdepth " << command.name << ": " << e.what() << " (see focusdepth " << command.name
              << " --help)\n";
    return 2;
  } catch (const Error& e) {  // bad input 2, a device fault 3 (program/error.hpp)
    std::cerr << "focusdepth " << command.name << ": " << e.what() << "\n";
    return e.exit_status();
  } catch (const std::exception& e) {
    std::cerr << "focusdepth " << command.name << ": internal error: " << e.what() << "\n";
    return 1;
  }
}

}  // namespace focusdepth
