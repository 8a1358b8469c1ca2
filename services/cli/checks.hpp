// Option checks with messages a user can act on (CLI11's own ranges print 1.8e308-digit
// bounds). Each names the value and what was expected; CLI11 puts the option's name first.
#pragma once

#include <CLI/CLI.hpp>

#include <cmath>
#include <cstdlib>
#include <string>

namespace echelon::cli {

// A finite number of seconds: > 0 (positive) or >= 0.
inline CLI::Validator seconds(bool positive) {
  return CLI::Validator(
      [positive](std::string& text) -> std::string {
        char* end = nullptr;
        const double v = std::strtod(text.c_str(), &end);
        if (text.empty() || *end || !std::isfinite(v) || v < 0.0 || (positive && v == 0.0))
          return "'" + text + "' is not a number of seconds " + (positive ? "> 0" : ">= 0");
        return "";
      },
      positive ? "SECONDS > 0" : "SECONDS >= 0");
}

// A whole number from 0 (a seed): no sign, no fraction; it must fit 64 bits.
inline CLI::Validator whole_number() {
  return CLI::Validator(
      [](std::string& text) -> std::string {
        if (text.empty() || text.find_first_not_of("0123456789") != std::string::npos ||
            text.size() > 19)
          return "'" + text + "' is not a whole number from 0 (up to 19 digits)";
        return "";
      },
      "UINT");
}

}  // namespace echelon::cli
