#pragma once
// A number given as text on a command line: the whole text must be one finite number ("12", "-0.5", "1e3"), so
// that "12x", "" or "nan" never pass as a value.
#include <optional>
#include <string>

namespace focusdepth {

std::optional<double> parse_number(const std::string& text);

}  // namespace focusdepth
