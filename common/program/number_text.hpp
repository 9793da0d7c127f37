#pragma once
// A number given as text on a command line: the whole text must be one finite decimal number ("12", "-0.5", "1e3",
// "010" is 10), so that "12x", "", "nan" or "0x10" never pass as a value.
#include <optional>
#include <string>

namespace focusdepth {

std::optional<double> parse_number(const std::string& text);

}  // namespace focusdepth
