#pragma once
// The one command-line layer of every executable (services, tools, `focusdepth` and its subcommands): the options
// are declared up front, so an unknown option or a missing value is a UsageError naming it; "--name value" and
// "--name=value" are the same; numbers are range-checked where they are read, the message naming the option and the
// value ("--sweeps: expected an integer >= 0, got 'abc'"). The standard options (--help, -h, --version,
// --log-level: program/standard_options.hpp) are known to every command line without being declared.
#include <cstdint>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "program/error.hpp"

namespace focusdepth {

// A bad command line: unknown option, missing value, wrong number. Exits 2 like any bad input.
class UsageError : public InputError {
 public:
  using InputError::InputError;
};

struct OptionSpec {
  std::string name;          // "-o", "--plan"
  bool takes_value = false;  // "--plan X" or "--plan=X"; otherwise a flag
};

class CommandLine {
 public:
  CommandLine(const std::vector<std::string>& args, std::vector<OptionSpec> specs);
  // argv as main() gets it: argv[0], the program, is not an argument.
  CommandLine(int argc, char** argv, std::vector<OptionSpec> specs);

  // Exactly `count` positional arguments, named in the message when missing or extra.
  void expect_positional(std::size_t count, const std::string& names) const;
  const std::vector<std::string>& positional() const { return positional_; }

  bool flag(const std::string& name) const;
  std::optional<std::string> value(const std::string& name) const;
  std::string value_or(const std::string& name, const std::string& fallback) const;
  std::string required(const std::string& name) const;
  int int_value(const std::string& name, int fallback, int min = std::numeric_limits<int>::min(),
                int max = std::numeric_limits<int>::max()) const;
  std::uint64_t uint64_value(const std::string& name, std::uint64_t fallback) const;
  double double_value(const std::string& name, double fallback, double min = std::numeric_limits<double>::lowest(),
                      double max = std::numeric_limits<double>::max()) const;
  // A comma-separated list of numbers, each within [min, max]; empty when the option is absent.
  std::vector<double> double_list(const std::string& name, double min, double max) const;
  std::string choice(const std::string& name, const std::vector<std::string>& choices,
                     const std::string& fallback) const;

 private:
  const OptionSpec* spec(const std::string& name) const;
  std::vector<OptionSpec> specs_;
  std::vector<std::string> positional_;
  std::vector<std::pair<std::string, std::string>> values_;  // last one wins
};

}  // namespace focusdepth
