#pragma once
// A number as messages and help texts show it: six significant digits (%g), "inf" and "-inf".
#include <cmath>
#include <cstdio>
#include <string>

namespace fathom {

inline std::string formatNumber(double value) {
  if (std::isinf(value)) return value > 0 ? "inf" : "-inf";
  char text[32];
  std::snprintf(text, sizeof text, "%g", value);
  return text;
}

}  // namespace fathom
