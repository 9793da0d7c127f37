#include "depth/depth_threshold.hpp"

#include <charconv>
#include <cmath>
#include <sstream>
#include <system_error>

#include "config/config_error.hpp"
#include "config/yaml_section.hpp"

namespace focusdepth {
namespace {

[[noreturn]] void bad_spec(const std::string& spec, const std::string& why) {
  throw InputError("depth threshold '" + spec + "': " + why +
                   " (expected \"none\", \"auto\", \"fixed:V\" or \"variable:SLOPE,SHIFT\")");
}

// The whole of `text` must be one finite decimal number.
double parse_number(const std::string& spec, const std::string& text, const char* what) {
  double v = 0;
  const char* end = text.data() + text.size();
  auto [ptr, ec] = std::from_chars(text.data(), end, v);
  if (text.empty() || ec != std::errc() || ptr != end || !std::isfinite(v)) {
    bad_spec(spec, std::string(what) + " '" + text + "' is not a finite number");
  }
  return v;
}

}  // namespace

DepthThreshold DepthThreshold::parse(const std::string& spec) {
  DepthThreshold t;
  if (spec == "none") return t;
  if (spec == "auto") {
    t.kind = Kind::automatic;
    return t;
  }
  const auto colon = spec.find(':');
  if (colon == std::string::npos) bad_spec(spec, "unknown kind");
  const std::string kind = spec.substr(0, colon), args = spec.substr(colon + 1);
  if (kind == "fixed") {
    t.kind = Kind::fixed;
    t.value = parse_number(spec, args, "value");
    if (t.value < 0) bad_spec(spec, "value must be >= 0");
  } else if (kind == "variable") {
    const auto comma = args.find(',');
    if (comma == std::string::npos) bad_spec(spec, "variable needs two numbers");
    t.kind = Kind::variable;
    t.slope = parse_number(spec, args.substr(0, comma), "slope");
    t.shift = parse_number(spec, args.substr(comma + 1), "shift");
  } else {
    bad_spec(spec, "unknown kind '" + kind + "'");
  }
  return t;
}

DepthThreshold DepthThreshold::from_yaml(YamlSection& section, const std::string& key, const std::string& fallback) {
  const std::string spec = section.get<std::string>(key, fallback);
  try {
    return parse(spec);
  } catch (const InputError& e) {
    section.fail(key, e.what());
  }
}

std::string DepthThreshold::to_string() const {
  std::ostringstream out;
  out.precision(17);
  switch (kind) {
    case Kind::none:
      return "none";
    case Kind::automatic: return "auto";
    case Kind::fixed:
      out << "fixed:" << value;
      break;
    case Kind::variable:
      out << "variable:" << slope << ',' << shift;
      break;
  }
  return out.str();
}

}  // namespace focusdepth
