#pragma once
// The decisions of empty-space skipping (docs/rendering.md): whether a region's value ranges can
// change a ray, where a ray leaves a brick or macro cell, and the frame's step-over verdicts. A
// compositor says what "cannot change the ray" means for its mode (unaffectedBy).
#include <algorithm>
#include <atomic>
#include <cstdint>

#include "fathom/render/FrameSetup.h"
#include "fathom/render/VolumeRay.h"

namespace fathom::raycast {

// Internal linkage, as for everything only RayTracer.cpp includes (RayMarch.h says why).
namespace {

// Whether no sample whose voxels lie in the value ranges `rangeOf` gives can change the ray.
template <class Compositor, class RangeOf>
bool canSkipRanges(const FrameSetup& frame, const Compositor& compositor, RangeOf rangeOf) {
  if constexpr (!Compositor::kSkipsEmptySpace) {
    return false;
  } else {
    for (int c = 0; c < frame.channelCount; ++c) {
      float low, high;
      if (!rangeOf(c, low, high)) return false;
      if (!compositor.unaffectedBy(c, low, high)) return false;
    }
    return true;
  }
}

// The same for the brick (level 0) or BrickMap macro cell `cell`, from the ranges the maps know.
template <class Compositor>
bool canSkipCell(const FrameSetup& frame, const Compositor& compositor, int level, const int64_t cell[3]) {
  return canSkipRanges(frame, compositor, [&](int c, float& low, float& high) {
    const BrickMap& map = *frame.maps[c];
    if (level == 0) return map.range(map.brickIndex(cell[0], cell[1], cell[2]), low, high);
    return map.macroRange(level, cell[0], cell[1], cell[2], low, high);
  });
}

// The brick (the field's, 32^3 typically; level 0) or the BrickMap macro cell `cell` of 2^level
// bricks per axis around a skippable tile: the ray's parameter where it leaves the region whose
// samples read only the cell's voxels (its last voxel layer, read together with the next cell's,
// excluded; seams inside a macro cell read only its bricks); -1 when p is not in that region.
inline double cellRegionExit(const FrameSetup& frame, const VolumeRay& ray, const float p[3], double t, int level,
                             const int64_t cell[3]) {
  const float size = float(frame.brickSize << level);
  const Index3& counts = level == 0 ? frame.brickCounts : frame.macroCounts[size_t(level - 1)];
  double exit = ray.tFar;
  for (int axis = 0; axis < 3; ++axis) {
    const int64_t b = cell[axis], count = counts[axis];
    float low = b == 0 ? -1e30f : float(b) * size;
    float high = b == count - 1 ? 1e30f : float(b + 1) * size - 1.f;
    if (p[axis] > high || p[axis] < low) return -1;
    double d = ray.direction[axis];
    if (d > 0) exit = std::min(exit, (double(high) - ray.origin[axis]) * ray.inverseDirection[axis]);
    if (d < 0) exit = std::min(exit, (double(low) - ray.origin[axis]) * ray.inverseDirection[axis]);
  }
  return std::max(exit, t);
}

// Whether this frame already found the tile skippable inside a brick that is not (yet known to
// be): then only the tile can be skipped, and the full decision (ranges, table, brick) need not
// be made again. Only dvr keeps verdicts: mip's and minip's depend on the ray's extreme so far.
template <class Compositor>
bool knownStepOver(const FrameSetup& frame, int64_t tileIndex) {
  if constexpr (Compositor::kKeepsVerdicts)
    return frame.tileVerdicts &&
           frame.tileVerdicts[size_t(tileIndex)].load(std::memory_order_relaxed) == FrameSetup::kStepOver;
  return false;
}

template <class Compositor>
void recordStepOver(const FrameSetup& frame, int64_t tileIndex) {
  if constexpr (Compositor::kKeepsVerdicts)
    if (frame.tileVerdicts)
      frame.tileVerdicts[size_t(tileIndex)].store(FrameSetup::kStepOver, std::memory_order_relaxed);
}

}  // namespace
}  // namespace fathom::raycast
