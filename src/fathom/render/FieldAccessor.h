#pragma once
// A per-thread (per-tile) reader of one field for the ray caster: it remembers the brick it last
// made sure of, so Field::ensure is called once per brick a ray enters, not once per sample, and
// it samples with precomputed strides and clamped, branch-free trilinear interpolation.
// Positions are continuous index coordinates (voxel centers at integers); values beyond the edge
// repeat the edge voxel (clamp to edge, as everywhere in fathom).
#include <algorithm>
#include <cmath>
#include <cstdint>

#include "fathom/render/BrickMap.h"

namespace fathom {

class FieldAccessor {
 public:
  explicit FieldAccessor(BrickMap& map) : map_(map) {
    const Grid& grid = map.field().grid();
    dims_ = grid.dims;
    strideY_ = grid.dims.x;
    strideZ_ = grid.dims.x * grid.dims.y;
    for (int axis = 0; axis < 3; ++axis) {
      maxPosition_[axis] = float(dims_[axis] - 1);
      maxBase_[axis] = std::max<int64_t>(dims_[axis] - 2, 0);
    }
    stepX_ = dims_.x > 1 ? 1 : 0;
    stepY_ = dims_.y > 1 ? strideY_ : 0;
    stepZ_ = dims_.z > 1 ? strideZ_ : 0;
  }

  // Makes the voxels sampled within `margin` (0 or 1 voxel) of position p readable.
  void require(float x, float y, float z, float margin) {
    int64_t lowX = base(x - margin, 0), lowY = base(y - margin, 1), lowZ = base(z - margin, 2);
    int64_t highX = std::min(base(x + margin, 0) + 1, dims_.x - 1), highY = std::min(base(y + margin, 1) + 1, dims_.y - 1),
            highZ = std::min(base(z + margin, 2) + 1, dims_.z - 1);
    if (lowX >= known_.lower.x && lowY >= known_.lower.y && lowZ >= known_.lower.z && highX < known_.upper.x &&
        highY < known_.upper.y && highZ < known_.upper.z)
      return;
    int shift = map_.brickShift();
    for (int64_t bz = lowZ >> shift; bz <= highZ >> shift; ++bz)
      for (int64_t by = lowY >> shift; by <= highY >> shift; ++by)
        for (int64_t bx = lowX >> shift; bx <= highX >> shift; ++bx) {
          int64_t brick = map_.brickIndex(bx, by, bz);
          if (!map_.ready(brick)) map_.ensure(bx, by, bz);
          map_.markTouched(brick);
        }
    if (!data_) data_ = map_.field().values().data();
    // Remember the brick holding the sample itself: most later samples fall inside it.
    int64_t cx = base(x, 0) >> shift, cy = base(y, 1) >> shift, cz = base(z, 2) >> shift;
    known_ = map_.brickBox(cx, cy, cz);
  }

  // Trilinear interpolation at p; require() must have covered p.
  float sample(float x, float y, float z) const {
    x = std::clamp(x, 0.f, maxPosition_[0]);
    y = std::clamp(y, 0.f, maxPosition_[1]);
    z = std::clamp(z, 0.f, maxPosition_[2]);
    int64_t ix = std::min(int64_t(x), maxBase_[0]), iy = std::min(int64_t(y), maxBase_[1]),
            iz = std::min(int64_t(z), maxBase_[2]);
    float fx = x - float(ix), fy = y - float(iy), fz = z - float(iz);
    const float* p = data_ + ix + iy * strideY_ + iz * strideZ_;
    float c00 = p[0] + (p[stepX_] - p[0]) * fx;
    float c10 = p[stepY_] + (p[stepY_ + stepX_] - p[stepY_]) * fx;
    float c01 = p[stepZ_] + (p[stepZ_ + stepX_] - p[stepZ_]) * fx;
    float c11 = p[stepZ_ + stepY_] + (p[stepZ_ + stepY_ + stepX_] - p[stepZ_ + stepY_]) * fx;
    float c0 = c00 + (c10 - c00) * fy;
    float c1 = c01 + (c11 - c01) * fy;
    return c0 + (c1 - c0) * fz;
  }

  // Gradient in physical units per index axis spacing (central differences one voxel apart);
  // require(p, 1) must have covered p.
  void gradient(float x, float y, float z, const float inverseTwoSpacing[3], float out[3]) const {
    out[0] = (sample(x + 1, y, z) - sample(x - 1, y, z)) * inverseTwoSpacing[0];
    out[1] = (sample(x, y + 1, z) - sample(x, y - 1, z)) * inverseTwoSpacing[1];
    out[2] = (sample(x, y, z + 1) - sample(x, y, z - 1)) * inverseTwoSpacing[2];
  }

 private:
  int64_t base(float position, int axis) const {
    return std::min(int64_t(std::clamp(position, 0.f, maxPosition_[axis])), maxBase_[axis]);
  }

  BrickMap& map_;
  const float* data_ = nullptr;
  Index3 dims_;
  int64_t strideY_, strideZ_, stepX_, stepY_, stepZ_;
  float maxPosition_[3];
  int64_t maxBase_[3];
  Box known_{};  // voxels known readable (the last brick made sure of); empty at first
};

}  // namespace fathom
