#pragma once
// --help (-h), --version and --log-level LEVEL, answered alike by every executable before its own parsing: the usage
// (then the standard options and the exit statuses, program/error.hpp), or "NAME VERSION", on stdout and exit 0, so
// that scripts and packagers can ask any binary without side effects; --log-level sets program/log.hpp's threshold.
#include <optional>
#include <string>
#include <vector>

namespace focusdepth {

// The exit code when the arguments are answered here: 0 after --help, -h or --version (the answer printed), 2 for
// a bad --log-level (the message logged, NAME first); else nullopt, with --log-level's threshold set when given.
std::optional<int> answer_standard_option(const std::string& name, int argc, char** argv, const std::string& usage);
std::optional<int> answer_standard_options(const std::string& name, const std::vector<std::string>& args,
                                           const std::string& usage);

// "NAME VERSION", e.g. "depth_fit 0.2.0".
std::string version_line(const std::string& name);

// What every --help ends with: the standard options, then the exit statuses.
std::string standard_help();

}  // namespace focusdepth
