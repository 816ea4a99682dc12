#pragma once
// The tile (8^3 voxels) a ray is in, walked tile by tile (a 3D DDA): samples up to exit() clamp
// into the tile and read only its 9^3 stored voxels (BrickMap). Faces are found from the ray's
// origin each time, not accumulated.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>

#include "fathom/render/BrickMap.h"
#include "fathom/render/VolumeRay.h"

namespace fathom::raycast {

// Internal linkage, as for everything only RayTracer.cpp includes (RayMarch.h says why).
namespace {

class TileWalk {
 public:
  TileWalk(const VolumeRay& ray, const Index3& tileCounts) : ray_(ray), counts_(tileCounts) {}

  // Starts over in the tile that holds position p.
  void start(const float p[3]) {
    constexpr float size = float(BrickMap::kTile);
    for (int axis = 0; axis < 3; ++axis) {
      tile[axis] = std::clamp<int64_t>(int64_t(std::floor(p[axis] * (1.f / size))), 0, counts_[axis] - 1);
      next_[axis] = faceAfter(axis, tile[axis]);
    }
  }

  // Into the next tile: through the nearest face (exit() is finite).
  void step() {
    int axis = next_[0] <= next_[1] ? (next_[0] <= next_[2] ? 0 : 2) : (next_[1] <= next_[2] ? 1 : 2);
    tile[axis] += ray_.direction[axis] > 0 ? 1 : -1;
    next_[axis] = faceAfter(axis, tile[axis]);
  }

  // The ray's parameter where it leaves the tile; infinity in the last tile.
  double exit() const { return std::min({next_[0], next_[1], next_[2]}); }

  int64_t tile[3];

 private:
  double faceAfter(int axis, int64_t b) const {
    constexpr double size = double(BrickMap::kTile);
    double d = ray_.direction[axis];
    if (d > 0 && b < counts_[axis] - 1) return (double(b + 1) * size - ray_.origin[axis]) * ray_.inverseDirection[axis];
    if (d < 0 && b > 0) return (double(b) * size - ray_.origin[axis]) * ray_.inverseDirection[axis];
    return std::numeric_limits<double>::infinity();
  }

  const VolumeRay& ray_;
  const Index3& counts_;
  double next_[3];  // the ray's parameter at the tile's far face per axis; infinity: no tile beyond
};

}  // namespace
}  // namespace fathom::raycast
