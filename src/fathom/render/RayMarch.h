#pragma once
// One ray's march through the volume, the same for every mode: tile by tile, it finds the tile,
// skips it (and the empty bricks and macro cells around it) or takes all its samples with the
// tile's constant-offset sampler, and hands every sample to the mode's compositor
// (Compositing.h, Projection.h, IsoSurface.h), which also says what may be skipped.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <utility>

#include "fathom/render/EmptySpace.h"
#include "fathom/render/FrameSetup.h"
#include "fathom/render/TileSampling.h"
#include "fathom/render/TileWalk.h"
#include "fathom/render/VolumeRay.h"

namespace fathom::raycast {

// Internal linkage for the march and the headers only it and RayTracer.cpp include: they are
// parts of one translation unit, and GCC inlines internal functions where it keeps external
// inline ones (the skipping decisions, called per tile) out of line.
namespace {

template <class Compositor>
class RayMarch {
 public:
  RayMarch(const FrameSetup& frame, const VolumeRay& ray) : frame_(frame), ray_(ray), walk_(ray, frame.tileCounts) {}

  // Marches until the ray leaves the volume or the compositor (made from frame, ray and `args`)
  // is done, and writes the compositor's result to `out`. The compositor is a local here, not
  // a member: its state then stays in registers, where through a pointer every sample stored it
  // (up to 7% more instructions in the projections).
  template <class... Args>
  void run(float out[4], Args&&... args) {
    Compositor compositor(frame_, ray_, std::forward<Args>(args)...);
    k_ = int64_t(std::ceil(ray_.tNear / frame_.step - ray_.offset));
    const float tLast = float(ray_.tFar);
    float p[3];
    ray_.at(ray_.sampleT(k_, frame_.step), p);
    walk_.start(p);
    for (;;) {
      float t = ray_.sampleT(k_, frame_.step);
      if (t > tLast) break;
      double exit = walk_.exit();
      if (exit <= double(t)) {  // the ray only grazes this tile between two samples
        walk_.step();
        continue;
      }
      const int64_t* tile = walk_.tile;
      const int64_t tileIndex = frame_.maps[0]->tileIndex(tile[0], tile[1], tile[2]);
      if (knownStepOver<Compositor>(frame_, tileIndex) && stepOver(exit)) continue;
      ray_.at(t, p);
      bool prepared;
      if (skippableTile(compositor, prepared)) {
        const Skip skip = skipFrom(compositor, p, t, exit, tileIndex);
        if (skip == Skip::RayDone) break;
        if (skip == Skip::Moved) continue;
      }
      // Sampling after all (an iso ray resuming inside a region it skipped): the values are needed.
      if (!prepared) prepareTile(compositor);
      enterTile(compositor, tileIndex);
      if (sampleTile(compositor, exit, tLast)) break;
      if (!(exit < std::numeric_limits<double>::infinity())) break;  // the last tile: all its samples are taken
      walk_.step();
    }
    compositor.finish(out, samples_);
  }

  int64_t samples() const { return samples_; }
  int64_t skipped() const { return skipped_; }  // positions skipped in empty space

 private:
  // Skipping decides on what is known without computing (the tile's range once prepared,
  // otherwise the field's bound: empty space far from any structure is never computed); sampling
  // needs the tile prepared. Returns whether the tile is prepared.
  bool rangeTile(const Compositor& compositor) {
    const int64_t* tile = walk_.tile;
    bool prepared = true;
    for (int c = 0; c < compositor.channels(); ++c)
      if (!frame_.skipping || !frame_.maps[c]->tileBound(tile[0], tile[1], tile[2], low_[c], high_[c])) {
        frame_.maps[c]->prepareTile(tile[0], tile[1], tile[2], low_[c], high_[c]);
      } else {
        prepared = false;
      }
    return prepared;
  }

  void prepareTile(const Compositor& compositor) {
    const int64_t* tile = walk_.tile;
    for (int c = 0; c < compositor.channels(); ++c)
      frame_.maps[c]->prepareTile(tile[0], tile[1], tile[2], low_[c], high_[c]);
  }

  bool skippable(const Compositor& compositor) const {
    return frame_.skipping && canSkipRanges(frame_, compositor, [&](int c, float& l, float& h) {
             l = low_[c], h = high_[c];
             return true;
           });
  }

  // Whether the current tile can be skipped; `prepared` says whether the decision needed its
  // values (the bound alone was not enough).
  bool skippableTile(const Compositor& compositor, bool& prepared) {
    prepared = rangeTile(compositor);
    bool skip = skippable(compositor);
    if (!skip && !prepared) {
      // The bound was too loose: with the tile's own range the decision is the one every
      // evaluation mode makes, so their images stay identical.
      prepareTile(compositor);
      prepared = true;
      skip = skippable(compositor);
    }
    return skip;
  }

  enum class Skip { None, Moved, RayDone };  // no sample passed; the march moved on; the ray is done

  // From the skippable tile at `p` as far as the skippable region reaches.
  Skip skipFrom(Compositor& compositor, const float p[3], float t, double exit, int64_t tileIndex) {
    const double end = skippableEnd(compositor, p, t, exit, tileIndex);
    if (end > ray_.tFar) return Skip::RayDone;
    return skipTo(compositor, end, exit);
  }

  // Where a skip from the skippable tile at `p` may go: past the tile, then whole empty bricks,
  // then whole empty macro cells (64^3, 128^3, ... voxels) in one step, seams between their bricks
  // included, so an empty ray crosses a handful of regions.
  double skippableEnd(const Compositor& compositor, const float p[3], float t, double exit, int64_t tileIndex) const {
    double end = exit;
    const int64_t* tile = walk_.tile;
    const int tileShift = frame_.brickShift - BrickMap::kTileShift;
    const int64_t brick[3] = {tile[0] >> tileShift, tile[1] >> tileShift, tile[2] >> tileShift};
    // Cells are nested (level L's cell holds the brick's >> L), so each level costs its range
    // check first and the ray's way through it only when it is skippable.
    for (int level = 0; level <= frame_.macroLevels; ++level) {
      const int64_t cell[3] = {brick[0] >> level, brick[1] >> level, brick[2] >> level};
      if (!canSkipCell(frame_, compositor, level, cell)) {
        if (level == 0) recordStepOver<Compositor>(frame_, tileIndex);
        break;
      }
      double cellExit = cellRegionExit(frame_, ray_, p, t, level, cell);
      if (cellExit < 0) break;
      end = std::max(end, cellExit);
    }
    return end;
  }

  // The first sample after parameter `end`: a multiplication, not a division, so a sample
  // rounded to just before a face is read correctly from the next tile too (its stored layer
  // overlaps).
  // Past the ray's exit every end is the same: an end at infinity (a region open to the volume's
  // face) would not fit the integer (undefined behaviour, found by UBSan).
  int64_t sampleAfter(double end) const {
    end = std::min(end, ray_.tFar + frame_.step);
    return int64_t(std::floor(end * frame_.inverseStep - ray_.offset)) + 1;
  }

  // Past a tile this frame already found skippable, without deciding again; false when that
  // passes no sample.
  bool stepOver(double exit) {
    const int64_t next = sampleAfter(exit);
    if (next <= k_) return false;
    skipped_ += next - k_;
    k_ = next;
    walk_.step();
    return true;
  }

  // Past the skippable region that ends at `end` (the tile's own end: `exit`). Compositing the
  // region (dvr's surface layers) may make the ray opaque.
  Skip skipTo(Compositor& compositor, double end, double exit) {
    int64_t next = sampleAfter(end);
    if constexpr (Compositor::kResumesInside) next -= 1;
    if (next <= k_) return Skip::None;
    skipped_ += next - k_;
    k_ = next;
    if (compositor.crossSkipped(low_)) return Skip::RayDone;
    if (!Compositor::kResumesInside && end == exit) {
      walk_.step();  // only this tile: the next sample lies beyond its face
      return Skip::Moved;
    }
    float p[3];
    ray_.at(ray_.sampleT(k_, frame_.step), p);
    walk_.start(p);
    return Skip::Moved;
  }

  void enterTile(const Compositor& compositor, int64_t tileIndex) {
    const int64_t* tile = walk_.tile;
    // One vector store: sampleTile reads it back as one vector, which cannot be forwarded from
    // three lane stores and waited for them at every tile (average frames took 16% longer).
    tileOrigin_ = Vec4f{float(tile[0] * BrickMap::kTile), float(tile[1] * BrickMap::kTile),
                        float(tile[2] * BrickMap::kTile), 0};
    for (int c = 0; c < compositor.channels(); ++c) {
      BrickMap& map = *frame_.maps[c];
      data_.values[c] = map.tileValues(tileIndex);
      if (compositor.wantsGradients(c)) {
        if (!map.gradientReady(tileIndex)) map.makeGradientTile(tile[0], tile[1], tile[2], true);
        data_.gradients[c] = map.readyTileGradients(tileIndex);
      }
    }
  }

  // The samples inside the tile, up to `exit`; true when the ray is done. The loop works on
  // locals: on the members, every sample stored them.
  bool sampleTile(Compositor& compositor, double exit, float tLast) {
    const float step = frame_.step;
    const Vec4f origin = ray_.origin4, direction = ray_.direction4, tileOrigin = tileOrigin_;
    const Vec4f maxPosition = frame_.maxPosition;
    int64_t k = k_, samples = samples_;
    const int64_t end =
        std::max(k + 1, int64_t(std::ceil(std::min(exit, double(tLast) + step) * frame_.inverseStep - ray_.offset)));
    bool done = false;
    for (; k < end; ++k) {
      const float t = ray_.sampleT(k, step);
      if (t > tLast) {
        done = true;
        break;
      }
      const TilePoint at = locate(origin + direction * t, tileOrigin, maxPosition);
      ++samples;
      if (compositor.sample(data_, at, t)) {
        done = true;
        break;
      }
    }
    k_ = k, samples_ = samples;
    return done;
  }

  const FrameSetup& frame_;
  const VolumeRay& ray_;
  TileWalk walk_;
  int64_t k_ = 0;         // the next sample's number
  int64_t samples_ = 0, skipped_ = 0;
  float low_[kMaxChannels], high_[kMaxChannels];  // the current tile's ranges (or bounds)
  Vec4f tileOrigin_ = {0, 0, 0, 0};  // first voxel of the tile being sampled
  TileData data_;
};

}  // namespace
}  // namespace fathom::raycast
