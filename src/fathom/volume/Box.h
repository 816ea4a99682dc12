#pragma once
// Integer index vectors and half-open boxes of voxels: the currency of regions, bricks and halos.
#include <algorithm>
#include <cstdint>

namespace fathom {

struct Index3 {
  int64_t x = 0, y = 0, z = 0;
  friend bool operator==(const Index3&, const Index3&) = default;
  int64_t operator[](int axis) const { return axis == 0 ? x : axis == 1 ? y : z; }
  int64_t& operator[](int axis) { return axis == 0 ? x : axis == 1 ? y : z; }
  int64_t product() const { return x * y * z; }
};

inline Index3 operator+(Index3 a, Index3 b) { return {a.x + b.x, a.y + b.y, a.z + b.z}; }
inline Index3 operator-(Index3 a, Index3 b) { return {a.x - b.x, a.y - b.y, a.z - b.z}; }

// Voxels [lower, upper) on each axis.
struct Box {
  Index3 lower;
  Index3 upper;

  friend bool operator==(const Box&, const Box&) = default;
  Index3 size() const { return {std::max<int64_t>(0, upper.x - lower.x), std::max<int64_t>(0, upper.y - lower.y),
                                std::max<int64_t>(0, upper.z - lower.z)}; }
  int64_t voxelCount() const { return size().product(); }
  bool empty() const { return voxelCount() == 0; }
  bool contains(Index3 p) const {
    return p.x >= lower.x && p.y >= lower.y && p.z >= lower.z && p.x < upper.x && p.y < upper.y &&
           p.z < upper.z;
  }
  bool contains(const Box& other) const {
    return other.empty() || (other.lower.x >= lower.x && other.lower.y >= lower.y && other.lower.z >= lower.z &&
                             other.upper.x <= upper.x && other.upper.y <= upper.y && other.upper.z <= upper.z);
  }
  Box grown(Index3 radius) const { return {lower - radius, upper + radius}; }
  Box intersected(const Box& other) const {
    return {{std::max(lower.x, other.lower.x), std::max(lower.y, other.lower.y), std::max(lower.z, other.lower.z)},
            {std::min(upper.x, other.upper.x), std::min(upper.y, other.upper.y), std::min(upper.z, other.upper.z)}};
  }
  // Linear index of p inside this box, x fastest.
  int64_t offset(Index3 p) const {
    Index3 s = size();
    return ((p.z - lower.z) * s.y + (p.y - lower.y)) * s.x + (p.x - lower.x);
  }
};

inline Box boxOf(Index3 dims) { return {{0, 0, 0}, dims}; }

}  // namespace fathom
