// Option checks for the command line that, unlike CLI11's Range and NonNegativeNumber, also
// refuse NaN (every comparison with NaN is false, so a plain range check lets it through) and
// refuse a minus sign on unsigned options (which the standard parsers wrap to 2^64 - 1).
#pragma once

#include <cmath>
#include <cstdlib>
#include <sstream>
#include <string>

#include <CLI/CLI.hpp>

namespace rsym {

// A finite number in [min, max].
inline CLI::Validator finite_range(double min, double max) {
  std::ostringstream range;
  range << "[" << min << ", " << max << "]";
  const std::string description = range.str();
  return CLI::Validator(
      [min, max, description](std::string& text) -> std::string {
        char* end = nullptr;
        const double value = std::strtod(text.c_str(), &end);
        if (text.empty() || *end != '\0') return "'" + text + "' is not a number";
        if (!std::isfinite(value)) return "'" + text + "' is not a finite number";
        if (!(value >= min && value <= max)) return "'" + text + "' is not in " + description;
        return std::string();
      },
      "FLOAT in " + description);
}

// Only decimal digits: no sign, no spaces (strtoull skips leading spaces and accepts " -1").
inline bool is_unsigned_integer_text(const std::string& text) {
  return !text.empty() && text.find_first_not_of("0123456789") == std::string::npos;
}

// A whole number written without a sign (for unsigned options).
inline CLI::Validator unsigned_integer_text() {
  return CLI::Validator(
      [](std::string& text) -> std::string {
        if (!is_unsigned_integer_text(text))
          return "'" + text + "' is not a non-negative whole number";
        return std::string();
      },
      "UINT");
}

}  // namespace rsym
