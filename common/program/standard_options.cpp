#include "program/standard_options.hpp"

#include <algorithm>
#include <iostream>

#include "program/error.hpp"
#include "program/log.hpp"
#include "program/version.hpp"

namespace focusdepth {

std::string version_line(const std::string& name) { return name + " " + kVersion; }

std::string standard_help() {
  return std::string("Every program also takes --log-level ") + log_level_choices() +
         " (default info; messages go to stderr,\ntimestamped, or with journald priorities under systemd), "
         "--help (-h) and --version.\n" +
         exit_status_help();
}

std::optional<int> answer_standard_options(const std::string& name, const std::vector<std::string>& args,
                                           const std::string& usage) {
  for (const std::string& a : args) {
    if (a == "--version") {
      std::cout << version_line(name) << "\n";
      return 0;
    }
    if (a == "--help" || a == "-h") {
      std::cout << usage << (usage.empty() || usage.back() != '\n' ? "\n" : "") << standard_help();
      return 0;
    }
  }
  for (std::size_t i = 0; i < args.size(); ++i) {
    std::string level;
    if (args[i] == "--log-level") {
      if (i + 1 >= args.size()) {
        log_error(name, ": option '--log-level' needs a value (", log_level_choices(), ")");
        return kExitBadInput;
      }
      level = args[++i];
    } else if (args[i].rfind("--log-level=", 0) == 0) {
      level = args[i].substr(12);
    } else {
      continue;
    }
    const std::optional<LogLevel> threshold = parse_log_level(level);
    if (!threshold) {
      log_error(name, ": --log-level: '", level, "' is not one of ", log_level_choices());
      return kExitBadInput;
    }
    set_log_level(*threshold);
  }
  return std::nullopt;
}

std::optional<int> answer_standard_option(const std::string& name, int argc, char** argv, const std::string& usage) {
  return answer_standard_options(name, std::vector<std::string>(argv + std::min(argc, 1), argv + argc), usage);
}

}  // namespace focusdepth
