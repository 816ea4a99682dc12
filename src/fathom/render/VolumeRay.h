#pragma once
// A pixel's ray in the volume's index space (voxel centers at integers): where it enters and
// leaves the volume's box, cut by the crop box and the clip planes, and where its samples lie.
#include <algorithm>
#include <cstdint>
#include <limits>

#include "fathom/render/FrameSetup.h"

namespace fathom::raycast {

// Internal linkage, as for everything only RayTracer.cpp includes (RayMarch.h says why).
namespace {

struct VolumeRay {
  float origin[3], direction[3];
  double inverseDirection[3];   // 0 along an axis the ray does not move on
  Vec4f origin4, direction4;    // origin and direction as vectors
  float towardsEye[3];          // back along the ray, in the volume's axes (physical, not index units)
  double tNear, tFar;           // the parameters where the ray enters and leaves the cut box
  float offset;                 // jitter: sample k lies at t = (k + offset) * step

  // Positions from the sample's number alone (not accumulated), so skipping a region leaves every
  // later sample exactly where it would have been.
  float sampleT(int64_t k, float step) const { return (float(k) + offset) * step; }
  void at(float t, float p[3]) const {
    p[0] = origin[0] + direction[0] * t, p[1] = origin[1] + direction[1] * t, p[2] = origin[2] + direction[2] * t;
  }
};

// A deterministic per-pixel offset in [0, 1): the same picture every time for a seed, no wood
// grain; frames of different seeds average to a picture without the grain either.
inline float jitterOf(int x, int y, uint32_t seed = 0) {
  uint32_t hash = uint32_t(x) * 0x8da6b343u ^ uint32_t(y) * 0xd8163841u ^ seed * 0x9e3779b9u;
  hash ^= hash >> 16;
  hash *= 0x7feb352du;
  hash ^= hash >> 15;
  hash *= 0x846ca68bu;
  hash ^= hash >> 16;
  return float(hash >> 8) * (1.0f / 16777216.0f);
}

// The ray through the center of pixel (px, py); false when it misses the cut volume.
inline bool castRay(const FrameSetup& frame, int px, int py, VolumeRay& out) {
  Ray ray = frame.camera.ray(px + 0.5, py + 0.5);
  const double* m = frame.toVolume;
  ray.origin = {m[0] * ray.origin.x + m[1] * ray.origin.y + m[2] * ray.origin.z,
                m[3] * ray.origin.x + m[4] * ray.origin.y + m[5] * ray.origin.z,
                m[6] * ray.origin.x + m[7] * ray.origin.y + m[8] * ray.origin.z};
  ray.direction = {m[0] * ray.direction.x + m[1] * ray.direction.y + m[2] * ray.direction.z,
                   m[3] * ray.direction.x + m[4] * ray.direction.y + m[5] * ray.direction.z,
                   m[6] * ray.direction.x + m[7] * ray.direction.y + m[8] * ray.direction.z};
  double origin[3], direction[3];
  for (int axis = 0; axis < 3; ++axis) {
    origin[axis] = ray.origin[axis] / frame.spacing[axis] + frame.center[axis];
    direction[axis] = ray.direction[axis] / frame.spacing[axis];
  }
  double tNear = 0, tFar = std::numeric_limits<double>::infinity();
  for (int axis = 0; axis < 3; ++axis) {
    if (direction[axis] == 0) {
      if (origin[axis] < frame.boxLow[axis] || origin[axis] > frame.boxHigh[axis]) return false;
      continue;
    }
    double t0 = (frame.boxLow[axis] - origin[axis]) / direction[axis];
    double t1 = (frame.boxHigh[axis] - origin[axis]) / direction[axis];
    if (t0 > t1) std::swap(t0, t1);
    tNear = std::max(tNear, t0);
    tFar = std::min(tFar, t1);
  }
  for (const auto& plane : frame.clipPlanes) {
    double f0 = plane[0] * origin[0] + plane[1] * origin[1] + plane[2] * origin[2] + plane[3];
    double f1 = plane[0] * direction[0] + plane[1] * direction[1] + plane[2] * direction[2];
    if (f1 == 0) {
      if (f0 < 0) return false;
    } else if (f1 > 0) {
      tNear = std::max(tNear, -f0 / f1);
    } else {
      tFar = std::min(tFar, -f0 / f1);
    }
  }
  if (!(tNear < tFar)) return false;
  for (int axis = 0; axis < 3; ++axis) {
    out.origin[axis] = float(origin[axis]), out.direction[axis] = float(direction[axis]);
    out.inverseDirection[axis] = out.direction[axis] != 0 ? 1.0 / double(out.direction[axis]) : 0.0;
  }
  out.origin4 = Vec4f{out.origin[0], out.origin[1], out.origin[2], 0};
  out.direction4 = Vec4f{out.direction[0], out.direction[1], out.direction[2], 0};
  out.towardsEye[0] = float(-ray.direction.x), out.towardsEye[1] = float(-ray.direction.y),
  out.towardsEye[2] = float(-ray.direction.z);
  out.tNear = tNear, out.tFar = tFar;
  out.offset = frame.jitter ? jitterOf(px, py, frame.jitterSeed) : 0.f;
  return true;
}

}  // namespace
}  // namespace fathom::raycast
