// Number checks for CLI11 options with short, exact messages.
//
// CLI11's PositiveNumber and NonNegativeNumber are ranges up to the largest double, so an error
// printed a 300-digit bound ("Value 0 not in range 0.000000 to 1797..."), and NaN passed them
// (NaN compares false with both bounds). These reject NaN and infinities and print bounds in
// their shortest form.
#ifndef CONCHRC_APP_CLI_CHECKS_H_
#define CONCHRC_APP_CLI_CHECKS_H_

#include <CLI/CLI.hpp>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <sstream>
#include <string>

namespace conchrc::app {

// A finite number in [low, high] (`high` may be infinity: no upper bound); `low_open` excludes
// `low` itself (a positive number), `high_open` excludes `high` (a fraction below 1).
inline CLI::Validator FiniteNumberIn(double low, double high, bool low_open = false,
                                     bool high_open = false) {
  std::ostringstream name;
  name << (low_open ? "(" : "[") << low << " .. " << high << (high_open ? ")" : "]");
  return CLI::Validator(
      [low, high, low_open, high_open](std::string& text) -> std::string {
        char* end = nullptr;
        const double value = std::strtod(text.c_str(), &end);
        const bool parsed = end != text.c_str() && *end == '\0';
        if (parsed && std::isfinite(value) && (low_open ? value > low : value >= low) &&
            (high_open ? value < high : value <= high)) {
          return "";
        }
        std::ostringstream message;
        message << "expected a finite number";
        if (low_open && low == 0 && std::isinf(high)) {
          message << " above 0";
        } else if (std::isinf(high)) {
          message << (low_open ? " above " : " of at least ") << low;
        } else {
          message << (low_open ? " above " : " from ") << low
                  << (high_open  ? " and below "
                      : low_open ? " and at most "
                                 : " to ")
                  << high;
        }
        message << ", got '" << text << "'";
        return message.str();
      },
      name.str());
}

inline CLI::Validator PositiveNumber() {
  return FiniteNumberIn(0.0, std::numeric_limits<double>::infinity(), /*low_open=*/true);
}

inline CLI::Validator NonNegativeNumber() {
  return FiniteNumberIn(0.0, std::numeric_limits<double>::infinity());
}

// A decimal integer without a sign (CLI11 reads "-1" into an unsigned option as 2^64 - 1).
inline CLI::Validator UnsignedInteger() {
  return CLI::Validator(
      [](std::string& text) -> std::string {
        if (!text.empty() && text.find_first_not_of("0123456789") == std::string::npos) return "";
        return "expected a non-negative integer, got '" + text + "'";
      },
      "UINT");
}

}  // namespace conchrc::app

#endif  // CONCHRC_APP_CLI_CHECKS_H_
