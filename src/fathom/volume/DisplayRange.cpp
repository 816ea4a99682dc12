#include "fathom/volume/DisplayRange.h"

#include <cmath>
#include <cstdio>

namespace fathom {

std::string formatDisplayRange(std::array<double, 2> range) {
  char text[64];
  std::snprintf(text, sizeof text, "%.17g %.17g", range[0], range[1]);
  return text;
}

std::optional<std::array<double, 2>> displayRangeOf(const Volume& volume) {
  auto found = volume.metadata.find(kDisplayRangeKey);
  if (found == volume.metadata.end()) return std::nullopt;
  double low = 0, high = 0;
  char extra = 0;
  if (std::sscanf(found->second.c_str(), "%lf %lf %c", &low, &high, &extra) != 2) return std::nullopt;
  if (!std::isfinite(low) || !std::isfinite(high) || !(low < high)) return std::nullopt;
  return std::array{low, high};
}

}  // namespace fathom
