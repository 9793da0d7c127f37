#include "program/number_text.hpp"

#include <cctype>
#include <cmath>
#include <stdexcept>

namespace focusdepth {

std::optional<double> parse_number(const std::string& text) {
  if (text.empty() || std::isspace(static_cast<unsigned char>(text.front()))) return std::nullopt;
  // Decimal only: stod also reads hexadecimal ("0x10" as 16, "0x1p3" as 8), which no option means.
  if (text.find_first_of("xX") != std::string::npos) return std::nullopt;
  std::size_t used = 0;
  double value = 0;
  try {
    value = std::stod(text, &used);
  } catch (const std::logic_error&) {  // invalid_argument, out_of_range
    return std::nullopt;
  }
  if (used != text.size() || !std::isfinite(value)) return std::nullopt;
  return value;
}

}  // namespace focusdepth
