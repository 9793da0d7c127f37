// focusdepth: the offline command line (render a simulated sweep, estimate depth from a sweep, evaluate accuracy).
// Subcommands register themselves (command.hpp); this only dispatches.
#include <iostream>
#include <string>
#include <vector>

#include "command.hpp"
#include "program/standard_options.hpp"

namespace {

void print_overview(std::ostream& out) {
  out << "usage: focusdepth <command> [options]   (focusdepth <command> --help for its options)\n\ncommands:\n";
  for (const auto* c : focusdepth::CommandRegistry::instance().all()) {
    out << "  " << c->name << std::string(c->name.size() < 10 ? 10 - c->name.size() : 1, ' ') << c->summary << "\n";
  }
}

}  // namespace

int main(int argc, char** argv) {
  const std::vector<std::string> args(argv + 1, argv + argc);
  if (args.empty()) {
    print_overview(std::cerr);
    return 2;
  }
  if (args[0] == "--version") {
    std::cout << focusdepth::version_line("focusdepth") << "\n";
    return 0;
  }
  if (args[0] == "--help" || args[0] == "-h" || args[0] == "help") {
    print_overview(std::cout);
    return 0;
  }
  const auto* command = focusdepth::CommandRegistry::instance().find(args[0]);
  if (!command) {
    std::cerr << "focusdepth: unknown command '" << args[0] << "'\n";
    print_overview(std::cerr);
    return 2;
  }
  return focusdepth::run_command(*command, {args.begin() + 1, args.end()});
}
