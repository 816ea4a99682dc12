#pragma once
// Which iso-values persist across detector scales: a boundary that is real shows up at every
// sigma at about the same intensity, while noise and texture peaks come and go.
#include <optional>
#include <vector>

#include "fathom/analysis/BoundaryIsovalues.h"

namespace fathom {

struct PersistentIsovalue {
  double value = 0;                      // mean of the matched peaks' values
  std::vector<std::optional<int>> rank;  // per scale: the matched peak's rank (0 = most prominent), if any
  int scales = 0;                        // how many scales have it
};

// Groups peaks of different scales whose values differ by at most `tolerance` (intensity),
// greedily from the most prominent; sorted by the number of scales, then by best rank.
std::vector<PersistentIsovalue> persistentIsovalues(const std::vector<ScaleIsovalues>& scales, double tolerance);

}  // namespace fathom
