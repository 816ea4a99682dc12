#pragma once
// Sampling inside one tile's 9^3 stored voxels (BrickMap): the tile-relative position found for
// all three axes at once, then trilinear interpolation at eight constant offsets from one base.
#include <cstdint>
#include <cstring>

#include "fathom/render/BrickMap.h"
#include "fathom/render/FrameSetup.h"
#include "fathom/render/Vec4.h"

namespace fathom::raycast {

// Internal linkage, as for everything only RayTracer.cpp includes (RayMarch.h says why).
namespace {

// A sample inside the current tile: p clamped to the volume, relative to the tile's first voxel.
struct TilePoint {
  int64_t base;  // index into the tile's 9^3 storage of the cell's lower corner
  float fx, fy, fz;
};

inline TilePoint locate(Vec4f position, Vec4f tileOrigin, Vec4f maxPosition) {
  const Vec4f zero = {0, 0, 0, 0};
  const Vec4i last = {BrickMap::kTile - 1, BrickMap::kTile - 1, BrickMap::kTile - 1, BrickMap::kTile - 1};
  position = position < zero ? zero : position;
  position = position > maxPosition ? maxPosition : position;
  Vec4f local = position - tileOrigin;
  // Truncation; a sample a rounding error outside the tile stays in its cell (weights off by ~1e-6).
  Vec4i index = __builtin_convertvector(local, Vec4i);
  index = index > last ? last : index;
  Vec4f fraction = local - __builtin_convertvector(index, Vec4f);
  TilePoint point;
  point.base = int64_t(index[0]) + BrickMap::kStored * (int64_t(index[1]) + BrickMap::kStored * int64_t(index[2]));
  point.fx = fraction[0], point.fy = fraction[1], point.fz = fraction[2];
  return point;
}

inline float tileSample(const float* values, const TilePoint& at) {
  constexpr int64_t sy = BrickMap::kStored, sz = BrickMap::kStored * BrickMap::kStored;
  const float* v = values + at.base;
  float c00 = v[0] + (v[1] - v[0]) * at.fx;
  float c10 = v[sy] + (v[sy + 1] - v[sy]) * at.fx;
  float c01 = v[sz] + (v[sz + 1] - v[sz]) * at.fx;
  float c11 = v[sy + sz] + (v[sy + sz + 1] - v[sy + sz]) * at.fx;
  float c0 = c00 + (c10 - c00) * at.fy;
  float c1 = c01 + (c11 - c01) * at.fy;
  return c0 + (c1 - c0) * at.fz;
}

// Trilinear interpolation of the 8 stored gradients, each loaded as four floats (the fourth is
// the next gradient's x, ignored; the allocation has one float to spare).
inline void tileGradient(const float* gradients, const TilePoint& at, float out[3]) {
  constexpr int64_t sy = 3 * BrickMap::kStored, sz = 3 * BrickMap::kStored * BrickMap::kStored;
  const float* g = gradients + 3 * at.base;
  auto load = [](const float* from) {
    Vec4f value;
    std::memcpy(&value, from, sizeof value);
    return value;
  };
  Vec4f g000 = load(g), g100 = load(g + 3), g010 = load(g + sy), g110 = load(g + sy + 3);
  Vec4f g001 = load(g + sz), g101 = load(g + sz + 3), g011 = load(g + sy + sz), g111 = load(g + sy + sz + 3);
  Vec4f c00 = g000 + (g100 - g000) * at.fx, c10 = g010 + (g110 - g010) * at.fx;
  Vec4f c01 = g001 + (g101 - g001) * at.fx, c11 = g011 + (g111 - g011) * at.fx;
  Vec4f c0 = c00 + (c10 - c00) * at.fy, c1 = c01 + (c11 - c01) * at.fy;
  Vec4f value = c0 + (c1 - c0) * at.fz;
  out[0] = value[0], out[1] = value[1], out[2] = value[2];
}

// The current tile's storage per channel, as the compositors read it.
struct TileData {
  const float* values[kMaxChannels];
  const float* gradients[kMaxChannels];  // only where the compositor asked for them
};

}  // namespace
}  // namespace fathom::raycast
