#pragma once
// --help (-h) and --version, answered alike by every executable before its own parsing: the usage (ending with the
// exit statuses, program/error.hpp), or "NAME VERSION", on stdout and exit 0, so that scripts and packagers can ask
// any binary without side effects.
#include <optional>
#include <string>

namespace focusdepth {

// The exit code (0) when an argument is --help, -h or --version (after printing the answer), else nullopt.
std::optional<int> answer_standard_option(const std::string& name, int argc, char** argv, const std::string& usage);

// "NAME VERSION", e.g. "depth_fit 0.2.0".
std::string version_line(const std::string& name);

}  // namespace focusdepth
