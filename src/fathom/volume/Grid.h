#pragma once
// The geometry of a volume: how many voxels, how far apart, where, and in which orientation.
#include <array>
#include <string>

#include "fathom/volume/Box.h"

namespace fathom {

struct Vec3 {
  double x = 0, y = 0, z = 0;
  friend bool operator==(const Vec3&, const Vec3&) = default;
  double operator[](int axis) const { return axis == 0 ? x : axis == 1 ? y : z; }
  double& operator[](int axis) { return axis == 0 ? x : axis == 1 ? y : z; }
};

struct Grid {
  Index3 dims;
  Vec3 spacing{1, 1, 1};  // physical distance between voxel centers along each index axis
  Vec3 origin;            // physical position of voxel (0,0,0)
  // Direction cosines: column `axis` (direction[row*3+axis]) is the physical direction of index
  // axis `axis`. Identity unless the format carries an orientation (NIfTI, NRRD, DICOM, MetaImage).
  std::array<double, 9> direction{1, 0, 0, 0, 1, 0, 0, 0, 1};
  std::string unit;  // "mm", "µm", ... empty when the file does not say

  int64_t voxelCount() const { return dims.product(); }
  Box bounds() const { return boxOf(dims); }
  int64_t index(int64_t x, int64_t y, int64_t z) const { return (z * dims.y + y) * dims.x + x; }
  bool hasOrientation() const {
    return direction != std::array<double, 9>{1, 0, 0, 0, 1, 0, 0, 0, 1};
  }
};

}  // namespace fathom
