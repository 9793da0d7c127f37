#include "program/command_line.hpp"

#include <algorithm>
#include <cmath>
#include <optional>
#include <sstream>

#include "program/number_text.hpp"

namespace focusdepth {
namespace {

// Known to every command line: the standard options (program/standard_options.hpp answers them).
const std::vector<OptionSpec> kStandardSpecs = {
    {"--help", false}, {"-h", false}, {"--version", false}, {"--log-level", true}};

// What a number option takes, for its message: "an integer", "an integer >= 0", "a number in [0.1, 10]".
template <class T>
std::string expected(const char* kind, T min, T max) {
  const bool low = min > std::numeric_limits<T>::lowest(), high = max < std::numeric_limits<T>::max();
  std::ostringstream m;
  m << "expected " << kind;
  if (low && high)
    m << " in [" << min << ", " << max << "]";
  else if (low)
    m << " >= " << min;
  else if (high)
    m << " <= " << max;
  return m.str();
}

}  // namespace

CommandLine::CommandLine(int argc, char** argv, std::vector<OptionSpec> specs)
    : CommandLine(std::vector<std::string>(argv + std::min(argc, 1), argv + argc), std::move(specs)) {}

CommandLine::CommandLine(const std::vector<std::string>& args, std::vector<OptionSpec> specs)
    : specs_(std::move(specs)) {
  for (std::size_t i = 0; i < args.size(); ++i) {
    const std::string& a = args[i];
    if (a.size() < 2 || a[0] != '-' || (a[1] >= '0' && a[1] <= '9')) {  // "-3" would be a number, not an option
      positional_.push_back(a);
      continue;
    }
    std::string name = a, inline_value;
    bool has_inline = false;
    if (const auto eq = a.find('='); eq != std::string::npos && a.rfind("--", 0) == 0) {
      name = a.substr(0, eq);
      inline_value = a.substr(eq + 1);
      has_inline = true;
    }
    const OptionSpec* s = spec(name);
    if (!s) throw UsageError("unknown option '" + name + "'");
    if (!s->takes_value) {
      if (has_inline) throw UsageError("option '" + name + "' takes no value");
      values_.emplace_back(name, "");
      continue;
    }
    if (!has_inline) {
      if (i + 1 >= args.size()) throw UsageError("option '" + name + "' needs a value");
      inline_value = args[++i];
    }
    values_.emplace_back(name, inline_value);
  }
}

const OptionSpec* CommandLine::spec(const std::string& name) const {
  for (const auto* list : {&specs_, &kStandardSpecs})
    for (const auto& s : *list)
      if (s.name == name) return &s;
  return nullptr;
}

void CommandLine::expect_positional(std::size_t count, const std::string& names) const {
  if (positional_.size() < count) throw UsageError("missing argument: " + names);
  if (positional_.size() > count) throw UsageError("unexpected argument '" + positional_[count] + "'");
}

bool CommandLine::flag(const std::string& name) const {
  for (const auto& [n, v] : values_)
    if (n == name) return true;
  return false;
}

std::optional<std::string> CommandLine::value(const std::string& name) const {
  std::optional<std::string> out;
  for (const auto& [n, v] : values_)
    if (n == name) out = v;
  return out;
}

std::string CommandLine::value_or(const std::string& name, const std::string& fallback) const {
  return value(name).value_or(fallback);
}

std::string CommandLine::required(const std::string& name) const {
  auto v = value(name);
  if (!v) throw UsageError("option '" + name + "' is required");
  return *v;
}

int CommandLine::int_value(const std::string& name, int fallback, int min, int max) const {
  const auto v = value(name);
  if (!v) return fallback;
  std::size_t pos = 0;
  long long x = 0;
  try {
    x = std::stoll(*v, &pos, 10);
  } catch (const std::exception&) {
    pos = 0;
  }
  if (pos == 0 || pos != v->size() || x < min || x > max)
    throw UsageError(name + ": " + expected("an integer", min, max) + ", got '" + *v + "'");
  return static_cast<int>(x);
}

std::uint64_t CommandLine::uint64_value(const std::string& name, std::uint64_t fallback) const {
  const auto v = value(name);
  if (!v) return fallback;
  std::size_t pos = 0;
  unsigned long long x = 0;
  try {
    x = std::stoull(*v, &pos, 10);
  } catch (const std::exception&) {
    pos = 0;
  }
  if (pos == 0 || pos != v->size() || (*v)[0] == '-')
    throw UsageError(name + ": expected an integer >= 0, got '" + *v + "'");
  return x;
}

double CommandLine::double_value(const std::string& name, double fallback, double min, double max) const {
  const auto v = value(name);
  if (!v) return fallback;
  const std::optional<double> x = parse_number(*v);
  if (!x || *x < min || *x > max) throw UsageError(name + ": " + expected("a number", min, max) + ", got '" + *v + "'");
  return *x;
}

std::vector<double> CommandLine::double_list(const std::string& name, double min, double max) const {
  const auto v = value(name);
  std::vector<double> out;
  if (!v) return out;
  std::size_t start = 0;
  while (start <= v->size()) {
    const std::size_t end = std::min(v->find(',', start), v->size());
    const std::string item = v->substr(start, end - start);
    const std::optional<double> x = parse_number(item);
    if (!x || *x < min || *x > max) {
      std::ostringstream m;
      m << name << ": '" << item << "' is not a number in [" << min << ", " << max << "]";
      throw UsageError(m.str());
    }
    out.push_back(*x);
    start = end + 1;
  }
  return out;
}

std::string CommandLine::choice(const std::string& name, const std::vector<std::string>& choices,
                                const std::string& fallback) const {
  const std::string v = value_or(name, fallback);
  std::string all;
  for (const auto& c : choices) {
    if (c == v) return v;
    all += (all.empty() ? "" : "|") + c;
  }
  throw UsageError(name + ": '" + v + "' is not one of " + all);
}

}  // namespace focusdepth
