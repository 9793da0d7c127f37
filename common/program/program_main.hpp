#pragma once
// What every executable's main shares, so that each main is only its own wiring: the standard options answered
// (program/standard_options.hpp), the arguments parsed against the program's declared options (program/
// command_line.hpp), and whatever the body throws turned into one "NAME: message" error line (program/log.hpp)
// and its exit status (program/error.hpp: 2 bad input, a UsageError pointing at NAME --help; 3 device fault;
// 1 anything else).
#include <functional>
#include <string>
#include <vector>

#include "program/command_line.hpp"

namespace focusdepth {

// Returns main()'s exit code: the body's, or the failure's.
int run_program(const std::string& name, int argc, char** argv, const std::string& usage,
                std::vector<OptionSpec> options, const std::function<int(const CommandLine&)>& body);

// Runs `work` and returns its exit code, or reports what it threw as "WHO: message" and returns that exit status.
int exit_status_reporting(const std::string& who, const std::function<int()>& work);

}  // namespace focusdepth
