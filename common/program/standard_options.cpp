#include "program/standard_options.hpp"

#include <iostream>

#include "program/error.hpp"
#include "program/version.hpp"

namespace focusdepth {

std::string version_line(const std::string& name) { return name + " " + kVersion; }

std::optional<int> answer_standard_option(const std::string& name, int argc, char** argv, const std::string& usage) {
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--version") {
      std::cout << version_line(name) << "\n";
      return 0;
    }
    if (a == "--help" || a == "-h") {
      std::cout << usage << (usage.empty() || usage.back() != '\n' ? "\n" : "") << exit_status_help();
      return 0;
    }
  }
  return std::nullopt;
}

}  // namespace focusdepth
