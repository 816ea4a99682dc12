#pragma once
// mip, minip, average and attenuated_mip: one value per channel along the ray (the largest, the
// smallest, the mean, the largest attenuated by what lies before it), shown through the channel's
// colormap; the channels' colors add up (Fiji's composite view).
#include <algorithm>
#include <cmath>
#include <limits>

#include "fathom/render/FrameSetup.h"
#include "fathom/render/TileSampling.h"
#include "fathom/render/VolumeRay.h"

namespace fathom::raycast {

// Internal linkage, as for everything only RayTracer.cpp includes (RayMarch.h says why).
namespace {

template <Mode mode, int fixedChannels>
class Projection {
  static_assert(mode == Mode::Mip || mode == Mode::Minip || mode == Mode::Average || mode == Mode::AttenuatedMip);

 public:
  static constexpr bool kSkipsEmptySpace = mode == Mode::Mip || mode == Mode::Minip;
  static constexpr bool kKeepsVerdicts = false;  // what can be skipped depends on the ray's extreme so far
  static constexpr bool kResumesInside = false;

  Projection(const FrameSetup& frame, const VolumeRay&) : frame_(frame) {
    for (int c = 0; c < channels(); ++c) {
      best_[c] = mode == Mode::Minip ? std::numeric_limits<float>::infinity() : -std::numeric_limits<float>::infinity();
      sum_[c] = 0;
    }
  }

  int channels() const { return fixedChannels > 0 ? fixedChannels : frame_.channelCount; }
  bool wantsGradients(int) const { return false; }
  // A region can only change the extreme with values beyond it.
  bool unaffectedBy(int c, float low, float high) const {
    if constexpr (mode == Mode::Mip) return high <= best_[c];
    return low >= best_[c];
  }
  bool crossSkipped(const float*) { return false; }

  // Never ends the ray: every sample may change the projection.
  bool sample(const TileData& tile, const TilePoint& at, float) {
    for (int c = 0; c < channels(); ++c) {
      const float value = tileSample(tile.values[c], at);
      if constexpr (mode == Mode::Mip) {
        best_[c] = std::max(best_[c], value);
      } else if constexpr (mode == Mode::Minip) {
        best_[c] = std::min(best_[c], value);
      } else if constexpr (mode == Mode::Average) {
        sum_[c] += value;
      } else {
        float u = std::clamp(frame_.rawTables[c]->normalized(value), 0.f, 1.f);
        sum_[c] += u * frame_.ratio;
        best_[c] = std::max(best_[c], u * std::exp(-frame_.attenuation * sum_[c]));
      }
    }
    return false;
  }

  // The sum of the channels' colors at their projected values; nothing without a sample. A mip
  // or minip whose samples were all NaN (missing data: the comparisons skip it) still holds its
  // starting infinity and shows nothing, as a ray that misses the volume.
  void finish(float out[4], int64_t samples) const {
    if (samples == 0) return;
    bool any = false;
    for (int c = 0; c < channels(); ++c) {
      const ColorTable& table = *frame_.rawTables[c];
      float value = best_[c];
      if constexpr (mode == Mode::Mip) if (value == -std::numeric_limits<float>::infinity()) continue;
      if constexpr (mode == Mode::Minip) if (value == std::numeric_limits<float>::infinity()) continue;
      any = true;
      if constexpr (mode == Mode::Average) value = sum_[c] / float(samples);
      if constexpr (mode == Mode::AttenuatedMip)
        value = float(table.low() + double(value) * (table.high() - table.low()));
      const ColorTable::Entry& entry = table.lookup(value);
      out[0] += entry.r, out[1] += entry.g, out[2] += entry.b;
    }
    if (any) out[3] = 1;
  }

 private:
  const FrameSetup& frame_;
  float best_[kMaxChannels], sum_[kMaxChannels];
};

}  // namespace
}  // namespace fathom::raycast
