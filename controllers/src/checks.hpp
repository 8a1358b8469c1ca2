// Parameter checks shared by the controllers' validate() functions (every problem is listed).
#pragma once

#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

namespace echelon::control::detail {

inline void positive(std::vector<std::string>& problems, const char* name, double v) {
  if (!(std::isfinite(v) && v > 0.0)) problems.push_back(std::string(name) + " must be > 0");
}

inline void non_negative(std::vector<std::string>& problems, const char* name, double v) {
  if (!(std::isfinite(v) && v >= 0.0)) problems.push_back(std::string(name) + " must be >= 0");
}

inline void throw_if(const std::vector<std::string>& problems, const char* what) {
  if (problems.empty()) return;
  std::string m = std::string("invalid ") + what + ":";
  for (const auto& p : problems) m += "\n  " + p;
  throw std::invalid_argument(m);
}

}  // namespace echelon::control::detail
