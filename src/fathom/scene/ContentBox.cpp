#include "fathom/scene/ContentBox.h"

#include <algorithm>
#include <cstdint>
#include <vector>

#include "fathom/core/Parallel.h"

namespace fathom {
namespace {

// How many voxels above the threshold lie in each plane across each axis.
struct Profiles {
  std::vector<int64_t> x, y, z;
  int64_t total = 0;
};

// The planes holding the `trim` fraction of the profile's voxels at each end are left out.
std::pair<int64_t, int64_t> trimmedSpan(const std::vector<int64_t>& profile, int64_t total, double trim) {
  const double cut = trim * double(total);
  int64_t low = 0, high = int64_t(profile.size()) - 1;
  for (double seen = 0; low < high && seen + double(profile[size_t(low)]) <= cut; ++low) seen += double(profile[size_t(low)]);
  for (double seen = 0; high > low && seen + double(profile[size_t(high)]) <= cut; --high) seen += double(profile[size_t(high)]);
  return {low, high + 1};
}

}  // namespace

std::optional<Box> contentBox(std::span<const float> values, Index3 dims, double threshold) {
  if (int64_t(values.size()) != dims.product() || values.empty()) return std::nullopt;
  const int64_t slice = dims.x * dims.y;
  Profiles profiles = parallelReduce(
      0, dims.z, 1, Profiles{},
      [&](int64_t begin, int64_t end, Profiles local) {
        if (local.x.empty()) local.x.assign(size_t(dims.x), 0), local.y.assign(size_t(dims.y), 0), local.z.assign(size_t(dims.z), 0);
        for (int64_t z = begin; z < end; ++z)
          for (int64_t y = 0; y < dims.y; ++y) {
            const float* row = values.data() + z * slice + y * dims.x;
            int64_t inRow = 0;
            for (int64_t x = 0; x < dims.x; ++x)
              if (row[x] > threshold) ++local.x[size_t(x)], ++inRow;
            local.y[size_t(y)] += inRow;
            local.z[size_t(z)] += inRow;
            local.total += inRow;
          }
        return local;
      },
      [](Profiles a, const Profiles& b) {
        if (a.x.empty()) return b;
        if (b.x.empty()) return a;
        for (size_t index = 0; index < a.x.size(); ++index) a.x[index] += b.x[index];
        for (size_t index = 0; index < a.y.size(); ++index) a.y[index] += b.y[index];
        for (size_t index = 0; index < a.z.size(); ++index) a.z[index] += b.z[index];
        a.total += b.total;
        return a;
      });
  if (profiles.total < 64) return std::nullopt;
  constexpr double kTrim = 0.005;
  const auto [x0, x1] = trimmedSpan(profiles.x, profiles.total, kTrim);
  const auto [y0, y1] = trimmedSpan(profiles.y, profiles.total, kTrim);
  const auto [z0, z1] = trimmedSpan(profiles.z, profiles.total, kTrim);
  return Box{{x0, y0, z0}, {x1, y1, z1}};
}

}  // namespace fathom
