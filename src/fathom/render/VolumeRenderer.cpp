#include "fathom/render/VolumeRenderer.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstring>
#include <limits>
#include <memory>
#include <mutex>
#include <string>

#if defined(__SSE__)
#include <immintrin.h>
#endif

#include "fathom/core/Error.h"
#include "fathom/core/Parallel.h"
#include "fathom/render/BrickMap.h"
#include "fathom/render/Camera.h"
#include "fathom/render/ColorTable.h"
#include "fathom/render/FieldAccessor.h"
#include "fathom/render/VectorMath.h"

namespace fathom {

struct VolumeRenderer::Channel {
  RenderChannel input;
  std::unique_ptr<BrickMap> map;
  std::optional<std::array<double, 2>> range;
  std::once_flag rangeOnce;
};

namespace {

enum class Mode { Dvr, Mip, Minip, Average, AttenuatedMip, Iso, Boundary };

Mode parseMode(const std::string& name) {
  if (name == "dvr") return Mode::Dvr;
  if (name == "mip") return Mode::Mip;
  if (name == "minip") return Mode::Minip;
  if (name == "average") return Mode::Average;
  if (name == "attenuated_mip") return Mode::AttenuatedMip;
  if (name == "iso") return Mode::Iso;
  if (name == "boundary") return Mode::Boundary;
  throw ParameterError("unknown render mode '" + name + "' (dvr, mip, minip, average, attenuated_mip, iso, boundary)");
}

typedef float Vec4f __attribute__((vector_size(16)));
typedef int32_t Vec4i __attribute__((vector_size(16)));

constexpr int kTile = 16;
constexpr float kOpaque = 0.99f;
constexpr int kMaxChannels = 8;
constexpr const char* kRenderCancelled = "render cancelled";

// A deterministic per-pixel offset in [0, 1): the same picture every time, no wood grain.
float jitterOf(int x, int y) {
  uint32_t hash = uint32_t(x) * 0x8da6b343u ^ uint32_t(y) * 0xd8163841u;
  hash ^= hash >> 16;
  hash *= 0x7feb352du;
  hash ^= hash >> 15;
  hash *= 0x846ca68bu;
  hash ^= hash >> 16;
  return float(hash >> 8) * (1.0f / 16777216.0f);
}

struct Lighting {
  bool enabled;
  float ambient, diffuse, specular, shininess;
  float flatGradient;  // below this magnitude there is no surface to light
  // specular * cosine^shininess at cosine = i / (kHighlightSteps - 1): no pow() per sample.
  static constexpr int kHighlightSteps = 1024;
  std::vector<float> highlight;
  void prepare() {
    highlight.resize(kHighlightSteps);
    for (int i = 0; i < kHighlightSteps; ++i)
      highlight[size_t(i)] = specular > 0 ? specular * std::pow(float(i) / (kHighlightSteps - 1), shininess) : 0.f;
  }
};

// 1/sqrt(x) for x > 0 to about 2e-7: the estimate and one Newton step, no square root and no
// division on the way from a sample to its color.
inline float inverseSqrt(float x) {
#if defined(__SSE__)
  float estimate = _mm_cvtss_f32(_mm_rsqrt_ss(_mm_set_ss(x)));
  return estimate * (1.5f - 0.5f * x * estimate * estimate);
#else
  return 1.f / std::sqrt(x);
#endif
}

// Blinn-Phong with a headlight (light and eye along the ray, so the half vector is the light
// direction); two-sided, since the gradient's sign depends on which side is brighter.
inline void shade(float rgb[3], const float gradient[3], const float towardsEye[3], const Lighting& light) {
  const float squared = gradient[0] * gradient[0] + gradient[1] * gradient[1] + gradient[2] * gradient[2];
  float cosine = 1;
  if (squared > light.flatGradient * light.flatGradient)
    cosine = std::min(std::fabs(gradient[0] * towardsEye[0] + gradient[1] * towardsEye[1] + gradient[2] * towardsEye[2]) *
                          inverseSqrt(squared),
                      1.f);
  float lit = light.ambient + light.diffuse * cosine;
  float highlight = light.highlight[size_t(cosine * float(Lighting::kHighlightSteps - 1) + 0.5f)];
  for (int c = 0; c < 3; ++c) rgb[c] = rgb[c] * lit + highlight;
}

// Everything a tile needs, fixed for the frame.
struct FrameSetup {
  Mode mode;
  int width, height;
  const Camera* camera;
  Vec3 spacing, center;  // index = toVolume(physical) / spacing + center
  double toVolume[9] = {1, 0, 0, 0, 1, 0, 0, 0, 1};  // world axes -> the volume's axes (inverse direction)
  float step;            // sample distance, physical
  double inverseStep;
  float ratio;           // step / reference distance (the smallest spacing)
  float boxLow[3], boxHigh[3];
  std::vector<std::array<double, 4>> clipPlanes;
  float inverseTwoSpacing[3];
  float maxPosition[3];  // dims - 1: positions beyond clamp to the edge voxels
  bool jitter;
  float background[4];
  std::vector<float> isoValues;
  std::optional<float> gradientThreshold;
  float attenuation;
  bool skipping;
  Index3 tileCounts, brickCounts;
  int64_t brickSize;
  int brickShift;
  int macroLevels = 0;
  std::vector<Index3> macroCounts;  // per BrickMap macro level 1..macroLevels
  // dvr: per tile, whether this frame found it empty inside a brick that is not (kStepOver), so
  // later rays step over it without its range, the table and the brick checks again. Which tiles
  // are empty depends only on the table and the tiles' ranges, both fixed for a frame (a range
  // only ever gets tighter), so the verdict holds for every ray of the frame.
  static constexpr uint8_t kUndecided = 0, kStepOver = 1;
  std::unique_ptr<std::atomic<uint8_t>[]> tileVerdicts;
  // Per visible channel:
  int channelCount = 0;
  BrickMap* maps[kMaxChannels];
  const ColorTable* tables[kMaxChannels];      // corrected for the sample distance
  const ColorTable* rawTables[kMaxChannels];   // as specified (colors; boundary opacities)
  Lighting lighting[kMaxChannels];
  float boundaryScale[kMaxChannels];           // gradient magnitude that means full opacity
  float opacityScale[kMaxChannels];
  // 1 - (1 - a)^ratio at a = i / (kOpacitySteps - 1), for opacities computed per sample (boundary).
  static constexpr int kOpacitySteps = 1024;
  std::vector<float> correctedOpacity;
};

struct TileCounters {
  int64_t rays = 0, samples = 0, skipped = 0;
};

inline uint8_t toByte(float value) { return uint8_t(std::clamp(value, 0.f, 1.f) * 255.f + 0.5f); }

class RayTracer {
 public:
  RayTracer(const FrameSetup& frame, TileCounters& counters) : frame_(frame), counters_(counters) {
    maxPosition4_ = Vec4f{frame.maxPosition[0], frame.maxPosition[1], frame.maxPosition[2], 0};
    for (int c = 0; c < frame.channelCount; ++c) accessors_[c].emplace(*frame.maps[c]);
  }

  // Returns premultiplied color and opacity of the volume alone (before the background).
  void trace(int px, int py, float out[4]) {
    out[0] = out[1] = out[2] = out[3] = 0;
    Ray ray = frame_.camera->ray(px + 0.5, py + 0.5);
    const double* m = frame_.toVolume;
    ray.origin = {m[0] * ray.origin.x + m[1] * ray.origin.y + m[2] * ray.origin.z,
                  m[3] * ray.origin.x + m[4] * ray.origin.y + m[5] * ray.origin.z,
                  m[6] * ray.origin.x + m[7] * ray.origin.y + m[8] * ray.origin.z};
    ray.direction = {m[0] * ray.direction.x + m[1] * ray.direction.y + m[2] * ray.direction.z,
                     m[3] * ray.direction.x + m[4] * ray.direction.y + m[5] * ray.direction.z,
                     m[6] * ray.direction.x + m[7] * ray.direction.y + m[8] * ray.direction.z};
    double origin[3], direction[3];
    for (int axis = 0; axis < 3; ++axis) {
      origin[axis] = ray.origin[axis] / frame_.spacing[axis] + frame_.center[axis];
      direction[axis] = ray.direction[axis] / frame_.spacing[axis];
    }
    double tNear = 0, tFar = std::numeric_limits<double>::infinity();
    for (int axis = 0; axis < 3; ++axis) {
      if (direction[axis] == 0) {
        if (origin[axis] < frame_.boxLow[axis] || origin[axis] > frame_.boxHigh[axis]) return;
        continue;
      }
      double t0 = (frame_.boxLow[axis] - origin[axis]) / direction[axis];
      double t1 = (frame_.boxHigh[axis] - origin[axis]) / direction[axis];
      if (t0 > t1) std::swap(t0, t1);
      tNear = std::max(tNear, t0);
      tFar = std::min(tFar, t1);
    }
    for (const auto& plane : frame_.clipPlanes) {
      double f0 = plane[0] * origin[0] + plane[1] * origin[1] + plane[2] * origin[2] + plane[3];
      double f1 = plane[0] * direction[0] + plane[1] * direction[1] + plane[2] * direction[2];
      if (f1 == 0) {
        if (f0 < 0) return;
      } else if (f1 > 0) {
        tNear = std::max(tNear, -f0 / f1);
      } else {
        tFar = std::min(tFar, -f0 / f1);
      }
    }
    if (!(tNear < tFar)) return;
    ++counters_.rays;
    for (int axis = 0; axis < 3; ++axis) {
      origin_[axis] = float(origin[axis]), direction_[axis] = float(direction[axis]);
      inverseDirection_[axis] = direction_[axis] != 0 ? 1.0 / double(direction_[axis]) : 0.0;
    }
    origin4_ = Vec4f{origin_[0], origin_[1], origin_[2], 0};
    direction4_ = Vec4f{direction_[0], direction_[1], direction_[2], 0};
    towardsEye_[0] = float(-ray.direction.x), towardsEye_[1] = float(-ray.direction.y), towardsEye_[2] = float(-ray.direction.z);
    tNear_ = tNear, tFar_ = tFar;
    offset_ = frame_.jitter ? jitterOf(px, py) : 0.f;
    switch (frame_.mode) {
      case Mode::Dvr: return march<Mode::Dvr>(out);
      case Mode::Mip: return march<Mode::Mip>(out);
      case Mode::Minip: return march<Mode::Minip>(out);
      case Mode::Average: return march<Mode::Average>(out);
      case Mode::AttenuatedMip: return march<Mode::AttenuatedMip>(out);
      case Mode::Iso: return march<Mode::Iso>(out);
      case Mode::Boundary: return march<Mode::Boundary>(out);
    }
  }

 private:
  // The tile (8^3 voxels) a ray is in, walked tile by tile (a 3D DDA): samples up to `exit` clamp
  // into the tile and read only its 9^3 stored voxels (BrickMap).
  struct TileWalk {
    int64_t tile[3];
    double next[3];  // the ray's parameter at the tile's far face per axis; infinity: no tile beyond
    double exit() const { return std::min({next[0], next[1], next[2]}); }
  };

  double faceAfter(int axis, int64_t b) const {
    constexpr double size = double(BrickMap::kTile);
    double d = direction_[axis];
    if (d > 0 && b < frame_.tileCounts[axis] - 1) return (double(b + 1) * size - origin_[axis]) * inverseDirection_[axis];
    if (d < 0 && b > 0) return (double(b) * size - origin_[axis]) * inverseDirection_[axis];
    return std::numeric_limits<double>::infinity();
  }

  void startWalk(TileWalk& walk, const float p[3]) const {
    constexpr float size = float(BrickMap::kTile);
    for (int axis = 0; axis < 3; ++axis) {
      walk.tile[axis] = std::clamp<int64_t>(int64_t(std::floor(p[axis] * (1.f / size))), 0, frame_.tileCounts[axis] - 1);
      walk.next[axis] = faceAfter(axis, walk.tile[axis]);
    }
  }

  // Into the next tile: through the nearest face (exit() is finite).
  void stepWalk(TileWalk& walk) const {
    int axis = walk.next[0] <= walk.next[1] ? (walk.next[0] <= walk.next[2] ? 0 : 2) : (walk.next[1] <= walk.next[2] ? 1 : 2);
    walk.tile[axis] += direction_[axis] > 0 ? 1 : -1;
    walk.next[axis] = faceAfter(axis, walk.tile[axis]);
  }

  // The brick (the field's, 32^3 typically; level 0) or the BrickMap macro cell `cell` of 2^level
  // bricks per axis around a skippable tile: the ray's parameter where it leaves the region whose
  // samples read only the cell's voxels (its last voxel layer, read together with the next cell's,
  // excluded; seams inside a macro cell read only its bricks); -1 when p is not in that region.
  double cellRegionExit(const float p[3], double t, int level, const int64_t cell[3]) const {
    const float size = float(frame_.brickSize << level);
    const Index3& counts = level == 0 ? frame_.brickCounts : frame_.macroCounts[size_t(level - 1)];
    double exit = tFar_;
    for (int axis = 0; axis < 3; ++axis) {
      const int64_t b = cell[axis], count = counts[axis];
      float low = b == 0 ? -1e30f : float(b) * size;
      float high = b == count - 1 ? 1e30f : float(b + 1) * size - 1.f;
      if (p[axis] > high || p[axis] < low) return -1;
      double d = direction_[axis];
      if (d > 0) exit = std::min(exit, (double(high) - origin_[axis]) * inverseDirection_[axis]);
      if (d < 0) exit = std::min(exit, (double(low) - origin_[axis]) * inverseDirection_[axis]);
    }
    return std::max(exit, t);
  }

  template <Mode mode>
  bool canSkipCell(int level, const int64_t cell[3], const float* best) const {
    return canSkipRanges<mode>(best, [&](int c, float& low, float& high) {
      const BrickMap& map = *frame_.maps[c];
      if (level == 0) return map.range(map.brickIndex(cell[0], cell[1], cell[2]), low, high);
      return map.macroRange(level, cell[0], cell[1], cell[2], low, high);
    });
  }

  // Whether this frame already found the tile skippable inside a brick that is not (yet known to
  // be): then only the tile can be skipped, and the full decision (ranges, table, brick) need not
  // be made again. Only dvr keeps verdicts: mip's and minip's depend on the ray's extreme so far.
  template <Mode mode>
  bool knownStepOver(int64_t tileIndex) const {
    if constexpr (mode == Mode::Dvr)
      return frame_.tileVerdicts &&
             frame_.tileVerdicts[size_t(tileIndex)].load(std::memory_order_relaxed) == FrameSetup::kStepOver;
    return false;
  }

  // Whether no sample whose voxels lie in the value ranges `rangeOf` gives can change the ray.
  template <Mode mode, class RangeOf>
  bool canSkipRanges(const float* best, RangeOf rangeOf) const {
    if constexpr (mode == Mode::Average || mode == Mode::AttenuatedMip || mode == Mode::Boundary) return false;
    for (int c = 0; c < frame_.channelCount; ++c) {
      float low, high;
      if (!rangeOf(c, low, high)) return false;
      if constexpr (mode == Mode::Dvr) {
        if (frame_.tables[c]->anyOpacity(low, high)) return false;
      } else if constexpr (mode == Mode::Mip) {
        if (!(high <= best[c])) return false;
      } else if constexpr (mode == Mode::Minip) {
        if (!(low >= best[c])) return false;
      } else if constexpr (mode == Mode::Iso) {
        // Skip only a brick on the same side of every iso-value as the last sample, so no
        // crossing can hide in it.
        if (!hasPrevious_[c]) return false;
        for (float iso : frame_.isoValues) {
          bool below = previous_[c] < iso;
          if (below ? !(high < iso) : !(low > iso)) return false;
        }
      }
    }
    return true;
  }

  // A sample inside the current tile: p clamped to the volume, relative to the tile's first voxel.
  struct TilePoint {
    int64_t base;  // index into the tile's 9^3 storage of the cell's lower corner
    float fx, fy, fz;
  };
  // All three axes at once in 4-wide vectors (GCC/Clang vector extensions: SSE, AVX or NEON).
  TilePoint locate(Vec4f position) const {
    const Vec4f zero = {0, 0, 0, 0};
    const Vec4i last = {BrickMap::kTile - 1, BrickMap::kTile - 1, BrickMap::kTile - 1, BrickMap::kTile - 1};
    position = position < zero ? zero : position;
    position = position > maxPosition4_ ? maxPosition4_ : position;
    Vec4f local = position - tileOrigin4_;
    // Truncation; a sample a rounding error outside the tile stays in its cell (weights off by ~1e-6).
    Vec4i index = __builtin_convertvector(local, Vec4i);
    index = index > last ? last : index;
    Vec4f fraction = local - __builtin_convertvector(index, Vec4f);
    TilePoint point;
    point.base = int64_t(index[0]) + BrickMap::kStored * (int64_t(index[1]) + BrickMap::kStored * int64_t(index[2]));
    point.fx = fraction[0], point.fy = fraction[1], point.fz = fraction[2];
    return point;
  }

  static float tileSample(const float* values, const TilePoint& at) {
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
  static void tileGradient(const float* gradients, const TilePoint& at, float out[3]) {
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

  float sampleAt(int c, const float p[3], int margin) {
    accessors_[c]->require(p[0], p[1], p[2], margin);
    return accessors_[c]->sample(p[0], p[1], p[2]);
  }

  void gradientAt(int c, const float p[3], float g[3]) {
    accessors_[c]->require(p[0], p[1], p[2], 1);
    accessors_[c]->cachedGradient(p[0], p[1], p[2], frame_.inverseTwoSpacing, g);
  }

  // The refined crossing of `iso` between parameters (ta, fa) and (tb, fb), values minus iso of
  // opposite signs: regula falsi, falling back to bisection when it stalls.
  float refine(int c, float iso, float ta, float fa, float tb, float fb) {
    for (int iteration = 0; iteration < 8; ++iteration) {
      float tm = fa != fb ? ta + (tb - ta) * fa / (fa - fb) : 0.5f * (ta + tb);
      float span = tb - ta;
      if (!(tm > ta + 0.05f * span && tm < tb - 0.05f * span)) tm = 0.5f * (ta + tb);
      float p[3] = {origin_[0] + direction_[0] * tm, origin_[1] + direction_[1] * tm, origin_[2] + direction_[2] * tm};
      float fm = sampleAt(c, p, 0) - iso;
      if (fm == 0) return tm;
      if ((fm < 0) == (fa < 0)) ta = tm, fa = fm;
      else tb = tm, fb = fm;
    }
    return fa != fb ? ta + (tb - ta) * fa / (fa - fb) : 0.5f * (ta + tb);
  }

  // One channel (the common case) is a compile-time constant, so per-channel state stays in registers.
  template <Mode mode>
  void march(float out[4]) {
    if (frame_.channelCount == 1) return marchChannels<mode, 1>(out);
    marchChannels<mode, 0>(out);
  }

  template <Mode mode, int fixedChannels>
  void marchChannels(float out[4]) {
    const int channels = fixedChannels > 0 ? fixedChannels : frame_.channelCount;
    const float step = frame_.step;
    float best[kMaxChannels], sum[kMaxChannels];
    for (int c = 0; c < channels; ++c) {
      best[c] = mode == Mode::Minip ? std::numeric_limits<float>::infinity() : -std::numeric_limits<float>::infinity();
      sum[c] = 0;
      hasPrevious_[c] = false;
    }
    float color[3] = {0, 0, 0}, alpha = 0;
    int64_t count = 0;
    float isoHitT = std::numeric_limits<float>::infinity();
    int isoChannel = -1;
    float isoValue = 0;
    constexpr bool needsGradient = mode == Mode::Dvr || mode == Mode::Boundary;
    const float* values[kMaxChannels];
    const float* gradients[kMaxChannels];
    ColorTable::Lookup lookups[kMaxChannels];
    // Surface layers: the cumulative depth at the last sample, and its color as composited.
    float previousDepth[kMaxChannels], previousColor[kMaxChannels][3];
    bool havePreviousDepth[kMaxChannels];
    for (int c = 0; c < channels; ++c) {
      lookups[c] = frame_.tables[c]->lookupView();
      havePreviousDepth[c] = false;
    }

    int64_t k = int64_t(std::ceil(tNear_ / step - offset_));
    const float tLast = float(tFar_);
    // Tile by tile: find the tile, skip it (and the empty bricks and macro cells around it) or
    // take all its samples with the tile's constant-offset sampler.
    TileWalk walk;
    {
      float t = (float(k) + offset_) * step;
      float p[3] = {origin_[0] + direction_[0] * t, origin_[1] + direction_[1] * t, origin_[2] + direction_[2] * t};
      startWalk(walk, p);
    }
    for (;;) {
      // Positions from the sample's number alone (not accumulated), so skipping a brick leaves
      // every later sample exactly where it would have been.
      float t = (float(k) + offset_) * step;
      if (t > tLast) break;
      double exit = walk.exit();
      if (exit <= double(t)) {  // the ray only grazes this tile between two samples
        stepWalk(walk);
        continue;
      }
      const int64_t* tile = walk.tile;
      const int64_t tileIndex = frame_.maps[0]->tileIndex(tile[0], tile[1], tile[2]);
      if (knownStepOver<mode>(tileIndex)) {
        const int64_t next = int64_t(std::floor(exit * frame_.inverseStep - offset_)) + 1;
        if (next > k) {  // what the skip below does for such a tile, without deciding again
          counters_.skipped += next - k;
          k = next;
          stepWalk(walk);
          continue;
        }
      }
      float p[3] = {origin_[0] + direction_[0] * t, origin_[1] + direction_[1] * t, origin_[2] + direction_[2] * t};
      // Skipping decides on what is known without computing (the tile's range once prepared,
      // otherwise the field's bound: empty space far from any structure is never computed);
      // sampling needs the tile prepared.
      float low[kMaxChannels], high[kMaxChannels];
      bool prepared = true;
      for (int c = 0; c < channels; ++c)
        if (!frame_.skipping || !frame_.maps[c]->tileBound(tile[0], tile[1], tile[2], low[c], high[c])) {
          frame_.maps[c]->prepareTile(tile[0], tile[1], tile[2], low[c], high[c]);
        } else {
          prepared = false;
        }
      auto skippable = [&] {
        return frame_.skipping && canSkipRanges<mode>(best, [&](int c, float& l, float& h) {
                 l = low[c], h = high[c];
                 return true;
               });
      };
      bool skip = skippable();
      if (!skip && !prepared) {
        // The bound was too loose: with the tile's own range the decision is the one every
        // evaluation mode makes, so their images stay identical.
        for (int c = 0; c < channels; ++c) frame_.maps[c]->prepareTile(tile[0], tile[1], tile[2], low[c], high[c]);
        prepared = true;
        skip = skippable();
      }
      if (skip) {
        // Whole empty bricks, then whole empty macro cells (64^3, 128^3, ... voxels) in one step,
        // seams between their bricks included: an empty ray crosses a handful of regions.
        double skipTo = exit;
        const int tileShift = frame_.brickShift - BrickMap::kTileShift;
        const int64_t brick[3] = {tile[0] >> tileShift, tile[1] >> tileShift, tile[2] >> tileShift};
        // Cells are nested (level L's cell holds the brick's >> L), so each level costs its range
        // check first and the ray's way through it only when it is skippable.
        for (int level = 0; level <= frame_.macroLevels; ++level) {
          const int64_t cell[3] = {brick[0] >> level, brick[1] >> level, brick[2] >> level};
          if (!canSkipCell<mode>(level, cell, best)) {
            if constexpr (mode == Mode::Dvr)
              if (level == 0 && frame_.tileVerdicts)
                frame_.tileVerdicts[size_t(tileIndex)].store(FrameSetup::kStepOver, std::memory_order_relaxed);
            break;
          }
          double cellExit = cellRegionExit(p, t, level, cell);
          if (cellExit < 0) break;
          skipTo = std::max(skipTo, cellExit);
        }
        if (skipTo > tFar_) break;
        // A multiplication, not a division: a sample rounded to just before the face is read
        // correctly from the next tile too (its stored layer overlaps).
        int64_t next = int64_t(std::floor(skipTo * frame_.inverseStep - offset_)) + 1;
        // An iso ray resumes at the last position inside the skipped region, so the crossing is
        // bracketed exactly as it would be without skipping.
        if constexpr (mode == Mode::Iso) next -= 1;
        if (next > k) {
          counters_.skipped += next - k;
          k = next;
          if constexpr (mode == Mode::Dvr) {
            // Every value in skipped regions has one cumulative depth (no surface interval lies in
            // their ranges, and successive regions share their face voxels): the step from the last
            // sample into them is composited here.
            for (int c = 0; c < channels; ++c)
              if (lookups[c].depths) {
                const float depth = lookups[c].depths[lookups[c].index(low[c])];
                if (havePreviousDepth[c]) {
                  // Composited now, in the last sample's color: the crossing lies between it and
                  // the skipped region.
                  const float a = 1 - std::exp(-std::fabs(depth - previousDepth[c]));
                  for (int i = 0; i < 3; ++i) color[i] += (1 - alpha) * a * previousColor[c][i];
                  alpha += (1 - alpha) * a;
                }
                previousDepth[c] = depth;
                havePreviousDepth[c] = true;
              }
            if (alpha >= kOpaque) break;
          }
          if (mode != Mode::Iso && skipTo == exit) {
            stepWalk(walk);  // only this tile: the next sample lies beyond its face
            continue;
          }
          t = (float(k) + offset_) * step;
          p[0] = origin_[0] + direction_[0] * t, p[1] = origin_[1] + direction_[1] * t, p[2] = origin_[2] + direction_[2] * t;
          startWalk(walk, p);
          continue;
        }
      }
      // Sampling after all (an iso ray resuming inside a region it skipped): the values are needed.
      if (!prepared)
        for (int c = 0; c < channels; ++c) frame_.maps[c]->prepareTile(tile[0], tile[1], tile[2], low[c], high[c]);
      for (int axis = 0; axis < 3; ++axis) tileOrigin4_[axis] = float(tile[axis] * BrickMap::kTile);
      for (int c = 0; c < channels; ++c) {
        values[c] = frame_.maps[c]->tileValues(tileIndex);
        if (needsGradient && (mode == Mode::Boundary || frame_.lighting[c].enabled)) {
          BrickMap& map = *frame_.maps[c];
          if (!map.gradientReady(tileIndex)) map.makeGradientTile(tile[0], tile[1], tile[2], true);
          gradients[c] = map.readyTileGradients(tileIndex);
        }
      }
      const int64_t end = std::max(k + 1, int64_t(std::ceil(std::min(exit, double(tLast) + step) * frame_.inverseStep - offset_)));
      for (; k < end; ++k) {
        t = (float(k) + offset_) * step;
        if (t > tLast) goto finished;
        const TilePoint at = locate(origin4_ + direction4_ * t);
        ++count;
        if constexpr (mode == Mode::Dvr || mode == Mode::Boundary) {
          float sampleColor[3] = {0, 0, 0}, sampleAlpha = 0, transmittance = 1, weight = 0;
          for (int c = 0; c < channels; ++c) {
            float value = tileSample(values[c], at);
            const int index = lookups[c].index(value);
            const ColorTable::Entry& entry = lookups[c].entries[index];
            float a;
            float g[3];
            bool haveGradient = false;
            if constexpr (mode == Mode::Dvr) {
              a = entry.a;
              if (lookups[c].depths) {
                // Surface layers: the depth of the values crossed since the last sample.
                const float depth = lookups[c].depths[index];
                if (!havePreviousDepth[c]) previousDepth[c] = depth, havePreviousDepth[c] = true;
                const float crossed = std::fabs(depth - previousDepth[c]);
                previousDepth[c] = depth;
                previousColor[c][0] = entry.r, previousColor[c][1] = entry.g, previousColor[c][2] = entry.b;  // shaded below
                if (crossed > 0.f) a = 1 - (1 - a) * std::exp(-crossed);
              }
              if (a <= 0.f) continue;
            } else {
              tileGradient(gradients[c], at, g);
              haveGradient = true;
              float magnitude = std::sqrt(g[0] * g[0] + g[1] * g[1] + g[2] * g[2]);
              if (frame_.gradientThreshold && magnitude < *frame_.gradientThreshold) continue;
              float base = std::min(magnitude * frame_.boundaryScale[c], 1.f) * frame_.opacityScale[c];
              base = std::min(base, 1.f);
              a = frame_.correctedOpacity[size_t(base * float(FrameSetup::kOpacitySteps - 1) + 0.5f)];
              if (a <= 0.f) continue;
            }
            float rgb[3] = {entry.r, entry.g, entry.b};
            if (frame_.lighting[c].enabled) {
              if (!haveGradient) tileGradient(gradients[c], at, g);
              shade(rgb, g, towardsEye_, frame_.lighting[c]);
            }
            if constexpr (mode == Mode::Dvr)
              if (lookups[c].depths)
                for (int i = 0; i < 3; ++i) previousColor[c][i] = rgb[i];
            transmittance *= 1 - a;
            weight += a;
            for (int i = 0; i < 3; ++i) sampleColor[i] += a * rgb[i];
          }
          if (weight <= 0) continue;
          sampleAlpha = 1 - transmittance;
          // One channel: sampleAlpha == weight, so no division.
          float scale = fixedChannels == 1 ? 1 - alpha : (1 - alpha) * sampleAlpha / weight;
          for (int i = 0; i < 3; ++i) color[i] += scale * sampleColor[i];
          alpha += (1 - alpha) * sampleAlpha;
          if (alpha >= kOpaque) goto finished;
        } else if constexpr (mode == Mode::Mip || mode == Mode::Minip) {
          for (int c = 0; c < channels; ++c) {
            float value = tileSample(values[c], at);
            best[c] = mode == Mode::Mip ? std::max(best[c], value) : std::min(best[c], value);
          }
        } else if constexpr (mode == Mode::Average) {
          for (int c = 0; c < channels; ++c) sum[c] += tileSample(values[c], at);
        } else if constexpr (mode == Mode::AttenuatedMip) {
          for (int c = 0; c < channels; ++c) {
            float u = std::clamp(frame_.rawTables[c]->normalized(tileSample(values[c], at)), 0.f, 1.f);
            sum[c] += u * frame_.ratio;
            best[c] = std::max(best[c], u * std::exp(-frame_.attenuation * sum[c]));
          }
        } else if constexpr (mode == Mode::Iso) {
          for (int c = 0; c < channels; ++c) {
            float value = tileSample(values[c], at);
            if (hasPrevious_[c]) {
              for (float iso : frame_.isoValues) {
                float fa = previous_[c] - iso, fb = value - iso;
                if ((fa < 0) == (fb < 0) && fb != 0 && fa != 0) continue;
                if (fa == 0 && fb == 0) continue;
                float hit = fa == 0 ? previousT_[c] : refine(c, iso, previousT_[c], fa, t, fb);
                if (hit < isoHitT) isoHitT = hit, isoChannel = c, isoValue = iso;
              }
            }
            previous_[c] = value;
            previousT_[c] = t;
            hasPrevious_[c] = true;
          }
          if (isoChannel >= 0) goto finished;
        }
      }
      if (!(exit < std::numeric_limits<double>::infinity())) break;  // the last tile: all its samples are taken
      stepWalk(walk);
    }
  finished:
    counters_.samples += count;

    if constexpr (mode == Mode::Dvr || mode == Mode::Boundary) {
      out[0] = color[0], out[1] = color[1], out[2] = color[2], out[3] = alpha;
    } else if constexpr (mode == Mode::Iso) {
      if (isoChannel < 0) return;
      int c = isoChannel;
      float p[3] = {origin_[0] + direction_[0] * isoHitT, origin_[1] + direction_[1] * isoHitT,
                    origin_[2] + direction_[2] * isoHitT};
      const ColorTable::Entry& entry = frame_.rawTables[c]->lookup(isoValue);
      float rgb[3] = {entry.r, entry.g, entry.b};
      if (frame_.lighting[c].enabled) {
        float g[3];
        gradientAt(c, p, g);
        shade(rgb, g, towardsEye_, frame_.lighting[c]);
      }
      out[0] = rgb[0], out[1] = rgb[1], out[2] = rgb[2], out[3] = 1;
    } else {
      if (count == 0) return;
      // Projections show each channel's colormap at the projected value, added across channels
      // (Fiji's composite view).
      for (int c = 0; c < channels; ++c) {
        float value = best[c];
        if constexpr (mode == Mode::Average) value = sum[c] / float(count);
        if constexpr (mode == Mode::AttenuatedMip) {
          const ColorTable& table = *frame_.rawTables[c];
          value = float(table.low() + double(value) * (table.high() - table.low()));
        }
        const ColorTable::Entry& entry = frame_.rawTables[c]->lookup(value);
        out[0] += entry.r, out[1] += entry.g, out[2] += entry.b;
      }
      out[3] = 1;
    }
  }

  const FrameSetup& frame_;
  TileCounters& counters_;
  std::optional<FieldAccessor> accessors_[kMaxChannels];
  float origin_[3], direction_[3], towardsEye_[3];
  Vec4f origin4_, direction4_;  // origin_ and direction_ as vectors (fourth lane unused)
  Vec4f tileOrigin4_ = {0, 0, 0, 0};  // first voxel of the tile being sampled
  Vec4f maxPosition4_;
  double inverseDirection_[3];
  double tNear_ = 0, tFar_ = 0;
  float offset_ = 0;
  float previous_[kMaxChannels];
  float previousT_[kMaxChannels];
  bool hasPrevious_[kMaxChannels];
};

double secondsSince(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

}  // namespace

VolumeRenderer::VolumeRenderer(std::vector<RenderChannel> channels, int levelFactor) : levelFactor_(levelFactor) {
  if (channels.empty()) throw ParameterError("nothing to render: no channels");
  if (levelFactor < 1) throw ParameterError("level factor must be at least 1 (got " + std::to_string(levelFactor) + ")");
  if (channels.size() > size_t(kMaxChannels))
    throw ParameterError("at most " + std::to_string(kMaxChannels) + " channels render together");
  for (const RenderChannel& input : channels)
    if (!input.field) throw ParameterError("render channel without a field");
  const Grid first = channels.front().field->grid();
  for (RenderChannel& input : channels) {
    if (!(input.field->grid().dims == first.dims) || !(input.field->grid().spacing == first.spacing))
      throw ParameterError("render channels must share one grid");
    auto channel = std::make_unique<Channel>();
    channel->map = std::make_unique<BrickMap>(*input.field);
    channel->input = std::move(input);
    channels_.push_back(std::move(channel));
  }
}

VolumeRenderer::~VolumeRenderer() = default;

void VolumeRenderer::replaceField(int index, std::shared_ptr<Field> field) {
  if (index < 0 || index >= channelCount()) throw ParameterError("render channel " + std::to_string(index) + " does not exist");
  if (!field) throw ParameterError("render channel without a field");
  Channel& old = *channels_[size_t(index)];
  old.map->reset(*field);  // checks the grid and brick size first
  auto channel = std::make_unique<Channel>();  // a fresh color range too
  channel->input = old.input;
  channel->input.field = std::move(field);
  channel->map = std::move(old.map);
  channels_[size_t(index)] = std::move(channel);
}

std::array<double, 2> VolumeRenderer::colorRange(int index) {
  Channel& channel = *channels_.at(size_t(index));
  std::call_once(channel.rangeOnce, [&] {
    const ColoringSettings& coloring = channel.input.coloring;
    float low, high;
    if (coloring.range) {
      channel.range = *coloring.range;
    } else if (channel.input.fallbackRange) {
      channel.range = channel.input.fallbackRange;
    } else if (channel.input.field->knownRange(low, high)) {
      channel.range = std::array<double, 2>{low, high};
    } else {
      Field& field = *channel.input.field;
      field.ensure(field.grid().bounds());
      std::span<const float> values = field.values();
      std::mutex mutex;
      double overallLow = std::numeric_limits<double>::infinity(), overallHigh = -overallLow;
      parallelFor(0, int64_t(values.size()), 1 << 16, [&](int64_t begin, int64_t end) {
        float partLow = std::numeric_limits<float>::infinity(), partHigh = -partLow;
        for (int64_t i = begin; i < end; ++i)
          if (std::isfinite(values[size_t(i)])) partLow = std::min(partLow, values[size_t(i)]), partHigh = std::max(partHigh, values[size_t(i)]);
        std::lock_guard lock(mutex);
        overallLow = std::min(overallLow, double(partLow));
        overallHigh = std::max(overallHigh, double(partHigh));
      });
      if (!(overallLow <= overallHigh)) overallLow = 0, overallHigh = 1;  // nothing finite
      channel.range = std::array<double, 2>{overallLow, overallHigh};
    }
  });
  return *channel.range;
}

Image VolumeRenderer::render(const RenderSettings& settings, RenderStats* stats, const CancelToken& cancel) {
  cancel.check(kRenderCancelled);
  auto start = std::chrono::steady_clock::now();
  FrameSetup frame;
  frame.mode = parseMode(settings.mode);
  const Grid& grid = channels_.front()->input.field->grid();
  frame.width = settings.view.width;
  frame.height = settings.view.height;
  Vec3 extent;
  for (int axis = 0; axis < 3; ++axis) {
    if (!(grid.spacing[axis] > 0)) throw ParameterError("voxel spacing must be positive to render");
    extent[axis] = double(grid.dims[axis]) * grid.spacing[axis];
  }
  Camera camera(settings.view, extent);
  frame.camera = &camera;
  frame.spacing = grid.spacing;
  for (int axis = 0; axis < 3; ++axis) {
    frame.center[axis] = 0.5 * double(grid.dims[axis] - 1);
    frame.boxLow[axis] = -0.5f;
    frame.boxHigh[axis] = float(grid.dims[axis]) - 0.5f;
    frame.inverseTwoSpacing[axis] = float(0.5 / grid.spacing[axis]);
    frame.maxPosition[axis] = float(grid.dims[axis] - 1);
  }
  // Index u of the full volume is index (u - shift) / levelFactor of this level (downsample()).
  const double level = levelFactor_, shift = (level - 1) / 2;
  if (settings.crop) {
    const auto& crop = *settings.crop;
    for (int axis = 0; axis < 3; ++axis) {
      frame.boxLow[axis] = std::max(frame.boxLow[axis], float((crop[size_t(2 * axis)] - shift) / level));
      frame.boxHigh[axis] = std::min(frame.boxHigh[axis], float((crop[size_t(2 * axis + 1)] - shift) / level));
    }
  }
  // a·u + d >= 0 with u = level·x + shift is a·x + (a·(shift, shift, shift) + d) / level >= 0.
  for (const auto& plane : settings.clipPlanes)
    frame.clipPlanes.push_back({plane[0], plane[1], plane[2], ((plane[0] + plane[1] + plane[2]) * shift + plane[3]) / level});
  if (settings.orientation && grid.hasOrientation()) {
    // The inverse of the direction cosines (columns: each index axis in world coordinates); they
    // are orthonormal in practice, the inverse keeps sheared ones right too.
    const auto& d = grid.direction;
    double determinant = d[0] * (d[4] * d[8] - d[5] * d[7]) - d[1] * (d[3] * d[8] - d[5] * d[6]) + d[2] * (d[3] * d[7] - d[4] * d[6]);
    if (std::fabs(determinant) > 1e-9) {
      const double inverse[9] = {(d[4] * d[8] - d[5] * d[7]) / determinant, (d[2] * d[7] - d[1] * d[8]) / determinant,
                                 (d[1] * d[5] - d[2] * d[4]) / determinant, (d[5] * d[6] - d[3] * d[8]) / determinant,
                                 (d[0] * d[8] - d[2] * d[6]) / determinant, (d[2] * d[3] - d[0] * d[5]) / determinant,
                                 (d[3] * d[7] - d[4] * d[6]) / determinant, (d[1] * d[6] - d[0] * d[7]) / determinant,
                                 (d[0] * d[4] - d[1] * d[3]) / determinant};
      std::copy(inverse, inverse + 9, frame.toVolume);
    }
  }
  double smallest = std::min({grid.spacing.x, grid.spacing.y, grid.spacing.z});
  if (!(settings.sampleDistance > 0)) throw ParameterError("sample distance must be > 0");
  frame.step = float(settings.sampleDistance * smallest);
  frame.inverseStep = 1.0 / double(frame.step);
  // Opacities are per smallest spacing of the full volume: a coarser level's samples lie
  // levelFactor times as far apart in those units.
  const double ratio = settings.sampleDistance * level;
  frame.ratio = float(ratio);
  frame.jitter = settings.jitter;
  for (int i = 0; i < 4; ++i) frame.background[i] = float(std::clamp(settings.background[size_t(i)], 0.0, 1.0));
  for (double iso : settings.isoValues) frame.isoValues.push_back(float(iso));
  if (frame.mode == Mode::Iso && frame.isoValues.empty()) throw ParameterError("iso mode needs at least one iso-value");
  if (settings.gradientThreshold) frame.gradientThreshold = float(*settings.gradientThreshold);
  frame.attenuation = float(settings.attenuation);
  frame.correctedOpacity.resize(FrameSetup::kOpacitySteps);
  for (int i = 0; i < FrameSetup::kOpacitySteps; ++i)
    frame.correctedOpacity[size_t(i)] = float(1 - std::pow(1 - double(i) / (FrameSetup::kOpacitySteps - 1), ratio));

  std::vector<ColorTable> rawTables, tables;
  std::vector<int> visible;
  for (size_t index = 0; index < channels_.size(); ++index)
    if (channels_[index]->input.coloring.visible) visible.push_back(int(index));
  rawTables.reserve(visible.size());
  tables.reserve(visible.size());
  frame.skipping = true;
  for (int index : visible) {
    Channel& channel = *channels_[size_t(index)];
    const ColoringSettings& coloring = channel.input.coloring;
    std::array<double, 2> range = colorRange(index);
    rawTables.emplace_back(coloring, range[0], range[1]);
    tables.push_back(rawTables.back().corrected(frame.ratio));
    int c = frame.channelCount++;
    frame.maps[c] = channel.map.get();
    frame.rawTables[c] = &rawTables.back();
    frame.tables[c] = &tables.back();
    double span = rawTables.back().high() - rawTables.back().low();
    frame.lighting[c] = {coloring.shading, float(coloring.ambient), float(coloring.diffuse), float(coloring.specular),
                         float(coloring.shininess), float(1e-6 * span / smallest), {}};
    frame.lighting[c].prepare();
    // A step across the whole range within about four voxels is a full-opacity boundary.
    frame.boundaryScale[c] = float(4 * smallest / span);
    frame.opacityScale[c] = float(coloring.opacityScale);
    channel.map->learnComputed();  // ranges of bricks the field computed since the last frame
    channel.map->clearTouched();
    if (channel.map->brickSize() != channels_[size_t(visible.front())]->map->brickSize()) frame.skipping = false;
  }
  if (frame.channelCount > 0) {
    frame.tileCounts = frame.maps[0]->tileCounts();
    // Surface layers composite across skipped regions (their depth), so their rays decide per tile.
    bool surfaceLayers = false;
    for (int c = 0; c < frame.channelCount; ++c) surfaceLayers |= !frame.tables[c]->surfaceDepths().empty();
    const size_t tiles = size_t(frame.tileCounts.product());
    if (frame.mode == Mode::Dvr && !surfaceLayers) {
      frame.tileVerdicts = std::make_unique<std::atomic<uint8_t>[]>(tiles);
      for (size_t tile = 0; tile < tiles; ++tile) frame.tileVerdicts[tile].store(FrameSetup::kUndecided, std::memory_order_relaxed);
    }
    frame.brickCounts = frame.maps[0]->counts();
    frame.brickSize = frame.maps[0]->brickSize();
    frame.brickShift = frame.maps[0]->brickShift();
    frame.macroLevels = frame.maps[0]->macroLevels();
    for (int level = 1; level <= frame.macroLevels; ++level) frame.macroCounts.push_back(frame.maps[0]->macroCounts(level));
  } else {
    frame.skipping = false;
  }
  double prepareSeconds = secondsSince(start);

  auto traceStart = std::chrono::steady_clock::now();
  Image image(frame.width, frame.height);
  int tilesX = (frame.width + kTile - 1) / kTile, tilesY = (frame.height + kTile - 1) / kTile;
  std::atomic<int64_t> rays{0}, samples{0}, skipped{0};
  std::atomic<bool> cancelled{false};
  parallelFor(0, int64_t(tilesX) * tilesY, 1, [&](int64_t begin, int64_t end) {
    TileCounters counters;
    for (int64_t tile = begin; tile < end; ++tile) {
      if (cancel.cancelled()) {
        cancelled = true;
        return;
      }
      RayTracer tracer(frame, counters);
      int x0 = int(tile % tilesX) * kTile, y0 = int(tile / tilesX) * kTile;
      for (int y = y0; y < std::min(y0 + kTile, frame.height); ++y)
        for (int x = x0; x < std::min(x0 + kTile, frame.width); ++x) {
          float volume[4] = {0, 0, 0, 0};
          if (frame.channelCount > 0) tracer.trace(x, y, volume);
          // The volume over the background, un-premultiplied for the file.
          const float* background = frame.background;
          float outAlpha = volume[3] + (1 - volume[3]) * background[3];
          uint8_t* pixel = image.pixel(x, y);
          for (int c = 0; c < 3; ++c) {
            float premultiplied = volume[c] + (1 - volume[3]) * background[3] * background[c];
            pixel[c] = toByte(outAlpha > 0 ? premultiplied / outAlpha : 0.f);
          }
          pixel[3] = toByte(outAlpha);
        }
    }
    rays += counters.rays;
    samples += counters.samples;
    skipped += counters.skipped;
  });
  if (cancelled) throw CancelledError(kRenderCancelled);
  if (stats) {
    stats->prepareSeconds = prepareSeconds;
    stats->traceSeconds = secondsSince(traceStart);
    stats->rays = rays;
    stats->samples = samples;
    stats->skippedSamples = skipped;
    stats->totalVoxels = grid.voxelCount();
    stats->touchedVoxels = 0;
    for (int c = 0; c < frame.channelCount; ++c)
      stats->touchedVoxels = std::max(stats->touchedVoxels, frame.maps[c]->touchedVoxels());
  }
  return image;
}

Image VolumeRenderer::renderPreview(const RenderSettings& settings, int factor, RenderStats* stats,
                                    const CancelToken& cancel) {
  if (factor <= 1) return render(settings, stats, cancel);
  RenderSettings coarse = settings;
  coarse.view.width = std::max(1, settings.view.width / factor);
  coarse.view.height = std::max(1, settings.view.height / factor);
  Image small = render(coarse, stats, cancel);
  // Bilinear enlargement to the requested size.
  Image image(settings.view.width, settings.view.height);
  double scaleX = double(small.width) / image.width, scaleY = double(small.height) / image.height;
  for (int y = 0; y < image.height; ++y) {
    double sy = std::clamp((y + 0.5) * scaleY - 0.5, 0.0, double(small.height - 1));
    int y0 = int(sy), y1 = std::min(y0 + 1, small.height - 1);
    double wy = sy - y0;
    for (int x = 0; x < image.width; ++x) {
      double sx = std::clamp((x + 0.5) * scaleX - 0.5, 0.0, double(small.width - 1));
      int x0 = int(sx), x1 = std::min(x0 + 1, small.width - 1);
      double wx = sx - x0;
      for (int c = 0; c < 4; ++c) {
        double top = small.pixel(x0, y0)[c] * (1 - wx) + small.pixel(x1, y0)[c] * wx;
        double bottom = small.pixel(x0, y1)[c] * (1 - wx) + small.pixel(x1, y1)[c] * wx;
        image.pixel(x, y)[c] = uint8_t(std::lround(top * (1 - wy) + bottom * wy));
      }
    }
  }
  return image;
}

Image renderField(std::shared_ptr<Field> field, const ColoringSettings& coloring, const RenderSettings& settings,
                  RenderStats* stats) {
  VolumeRenderer renderer({RenderChannel{std::move(field), coloring, std::nullopt}});
  return renderer.render(settings, stats);
}

}  // namespace fathom
