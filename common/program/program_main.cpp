#include "program/program_main.hpp"

#include "program/log.hpp"
#include "program/standard_options.hpp"
#include "program/version.hpp"

namespace focusdepth {

int exit_status_reporting(const std::string& who, const std::function<int()>& work) {
  try {
    return work();
  } catch (const UsageError& e) {
    log_error(who, ": ", e.what(), " (see ", who, " --help)");
    return e.exit_status();
  } catch (const std::exception& e) {  // bad input 2, a device fault 3, else 1
    log_error(who, ": ", e.what());
    return exit_status_of(e);
  }
}

int run_program(const std::string& name, int argc, char** argv, const std::string& usage,
                std::vector<OptionSpec> options, const std::function<int(const CommandLine&)>& body) {
  if (const auto code = answer_standard_option(name, argc, argv, usage)) return *code;
  return exit_status_reporting(name, [&] {
    const CommandLine args(argc, argv, std::move(options));
    log_debug(name, ": version ", kVersion);
    return body(args);
  });
}

}  // namespace focusdepth
