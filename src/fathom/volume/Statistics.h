#pragma once
#include <cstdint>
#include <span>
#include <vector>

namespace fathom {

struct Statistics {
  double min = 0, max = 0, mean = 0, std = 0;  // std: population standard deviation
  int64_t count = 0;
  int64_t nonFiniteCount = 0;  // NaN and infinities, excluded from everything else
  // Quantiles at `levels` (e.g. 0.01, 0.5, 0.99): the value of rank floor(level * (count-1)) in
  // sorted order (numpy's method='lower'), read off a 65536-bin histogram, so within
  // (max-min)/65535 of the exact value.
  std::vector<double> levels;
  std::vector<double> quantiles;
};

Statistics computeStatistics(std::span<const float> values,
                             std::vector<double> quantileLevels = {0.01, 0.05, 0.25, 0.5, 0.75, 0.95, 0.99});

}  // namespace fathom
