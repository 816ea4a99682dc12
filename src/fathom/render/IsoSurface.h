#pragma once
// iso: the first crossing of any iso-value by any channel, refined between the two samples that
// bracket it, colored by the channel's colormap at that value and shaded by the gradient there.
#include <limits>
#include <optional>

#include "fathom/render/FieldAccessor.h"
#include "fathom/render/FrameSetup.h"
#include "fathom/render/TileSampling.h"
#include "fathom/render/VolumeRay.h"

namespace fathom::raycast {

// Internal linkage, as for everything only RayTracer.cpp includes (RayMarch.h says why).
namespace {

template <int fixedChannels>
class IsoSurface {
 public:
  static constexpr bool kSkipsEmptySpace = true;
  static constexpr bool kKeepsVerdicts = false;  // what can be skipped depends on the last sample
  // After a skip the ray resumes at the last position inside the skipped region, so the crossing
  // is bracketed exactly as it would be without skipping.
  static constexpr bool kResumesInside = true;

  // `accessors`: one per channel, for samples off the march's positions.
  IsoSurface(const FrameSetup& frame, const VolumeRay& ray, std::optional<FieldAccessor>* accessors)
      : frame_(frame), ray_(ray), accessors_(accessors) {
    for (int c = 0; c < channels(); ++c) hasPrevious_[c] = false;
  }

  int channels() const { return fixedChannels > 0 ? fixedChannels : frame_.channelCount; }
  bool wantsGradients(int) const { return false; }
  // Only a region on the same side of every iso-value as the last sample: no crossing can hide in it.
  bool unaffectedBy(int c, float low, float high) const {
    if (!hasPrevious_[c]) return false;
    for (float iso : frame_.isoValues) {
      bool below = previous_[c] < iso;
      if (below ? !(high < iso) : !(low > iso)) return false;
    }
    return true;
  }
  bool crossSkipped(const float*) { return false; }

  // True once a crossing is found.
  bool sample(const TileData& tile, const TilePoint& at, float t) {
    for (int c = 0; c < channels(); ++c) {
      float value = tileSample(tile.values[c], at);
      if (hasPrevious_[c]) findCrossings(c, value, t);
      previous_[c] = value;
      previousT_[c] = t;
      hasPrevious_[c] = true;
    }
    return hitChannel_ >= 0;
  }

  // Opaque at the hit, nothing without one.
  void finish(float out[4], int64_t) {
    if (hitChannel_ < 0) return;
    int c = hitChannel_;
    float p[3];
    ray_.at(hitT_, p);
    const ColorTable::Entry& entry = frame_.rawTables[c]->lookup(hitValue_);
    float rgb[3] = {entry.r, entry.g, entry.b};
    if (frame_.lighting[c].enabled) {
      float g[3];
      gradientAt(c, p, g);
      shade(rgb, g, ray_.towardsEye, frame_.lighting[c]);
    }
    out[0] = rgb[0], out[1] = rgb[1], out[2] = rgb[2], out[3] = 1;
  }

 private:
  // Between the last sample of channel c and this one (`value` at t): keeps the nearest crossing.
  void findCrossings(int c, float value, float t) {
    for (float iso : frame_.isoValues) {
      float fa = previous_[c] - iso, fb = value - iso;
      if ((fa < 0) == (fb < 0) && fb != 0 && fa != 0) continue;
      if (fa == 0 && fb == 0) continue;
      float hit = fa == 0 ? previousT_[c] : refine(c, iso, previousT_[c], fa, t, fb);
      if (hit < hitT_) hitT_ = hit, hitChannel_ = c, hitValue_ = iso;
    }
  }

  // The refined crossing of `iso` between parameters (ta, fa) and (tb, fb), values minus iso of
  // opposite signs: regula falsi, falling back to bisection when it stalls.
  float refine(int c, float iso, float ta, float fa, float tb, float fb) {
    for (int iteration = 0; iteration < 8; ++iteration) {
      float tm = fa != fb ? ta + (tb - ta) * fa / (fa - fb) : 0.5f * (ta + tb);
      float span = tb - ta;
      if (!(tm > ta + 0.05f * span && tm < tb - 0.05f * span)) tm = 0.5f * (ta + tb);
      float p[3] = {ray_.origin[0] + ray_.direction[0] * tm, ray_.origin[1] + ray_.direction[1] * tm,
                    ray_.origin[2] + ray_.direction[2] * tm};
      float fm = sampleAt(c, p, 0) - iso;
      if (fm == 0) return tm;
      if ((fm < 0) == (fa < 0)) ta = tm, fa = fm;
      else tb = tm, fb = fm;
    }
    return fa != fb ? ta + (tb - ta) * fa / (fa - fb) : 0.5f * (ta + tb);
  }

  float sampleAt(int c, const float p[3], int margin) {
    accessors_[c]->require(p[0], p[1], p[2], margin);
    return accessors_[c]->sample(p[0], p[1], p[2]);
  }

  void gradientAt(int c, const float p[3], float g[3]) {
    accessors_[c]->require(p[0], p[1], p[2], 1);
    accessors_[c]->cachedGradient(p[0], p[1], p[2], frame_.inverseTwoSpacing, g);
  }

  const FrameSetup& frame_;
  const VolumeRay& ray_;
  std::optional<FieldAccessor>* accessors_;
  float previous_[kMaxChannels], previousT_[kMaxChannels];
  bool hasPrevious_[kMaxChannels];
  float hitT_ = std::numeric_limits<float>::infinity();
  int hitChannel_ = -1;
  float hitValue_ = 0;
};

}  // namespace
}  // namespace fathom::raycast
