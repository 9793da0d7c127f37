// focusdepth: the offline command line (render a simulated sweep, estimate depth from a sweep, evaluate accuracy).
// Subcommands register themselves (command.hpp); this only dispatches.
#include <iostream>
#include <string>
#include <vector>

#include "focusdepth/command.hpp"
#include "program/log.hpp"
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
  std::vector<std::string> args(argv + 1, argv + argc);
  // `focusdepth --log-level debug CMD ...` as well as `focusdepth CMD --log-level debug ...` (run_command).
  while (args.size() >= 2 && args[0] == "--log-level") {
    if (const auto code = focusdepth::answer_standard_options("focusdepth", {args[0], args[1]}, "")) return *code;
    args.erase(args.begin(), args.begin() + 2);
  }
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
    std::cout << "\n" << focusdepth::standard_help();
    return 0;
  }
  const auto* command = focusdepth::CommandRegistry::instance().find(args[0]);
  if (!command) {
    focusdepth::log_error("focusdepth: unknown command '", args[0], "' (see focusdepth --help)");
    return 2;
  }
  return focusdepth::run_command(*command, {args.begin() + 1, args.end()});
}
