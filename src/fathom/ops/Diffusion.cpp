#include "fathom/ops/Diffusion.h"

#include <algorithm>
#include <bit>
#include <cstdint>
#include <cmath>
#include <vector>

#include "fathom/core/Parallel.h"
#include "fathom/ops/Scratch.h"

namespace fathom {

const OperationInfo& Diffusion::describe() {
  static const OperationInfo info{
      "diffusion",
      OperationKind::Iterative,
      "Perona-Malik anisotropic diffusion: smooths inside regions, keeps edges stronger than K",
      {ParamSpec{.name = "iterations", .type = ParamType::Integer, .defaultValue = 5.0, .minimum = 1, .maximum = 100,
                 .help = "number of explicit time steps (each reaches one voxel further)"},
       ParamSpec{.name = "dt", .type = ParamType::Number, .defaultValue = 1.0 / 7.0, .minimum = 0,
                 .maximum = 1.0 / 7.0, .minimumExclusive = true, .help = "time step; at most 1/7 for stability"},
       ParamSpec{.name = "conductance", .type = ParamType::Number, .defaultValue = 1.0, .required = true, .minimum = 0,
                 .minimumExclusive = true, .unit = "intensity",
                 .help = "K: intensity differences well below K are smoothed, well above K kept"},
       ParamSpec{.name = "function", .type = ParamType::Choice, .defaultValue = std::string("exp"),
                 .choices = {"exp", "quadratic"},
                 .help = "conductance g(s): exp(-(s/K)^2) or 1/(1+(s/K)^2)"}}};
  return info;
}

Diffusion::Diffusion(ParamSet params, const SourceInfo&)
    : iterations_(params.integer("iterations")),
      dt_(float(params.number("dt"))),
      inverseConductanceSquared_(float(1.0 / (params.number("conductance") * params.number("conductance")))),
      exponential_(params.choice("function") == "exp") {
  params_ = std::move(params);
}

namespace {
// exp(x) for x <= 0 in float, written so the compiler vectorizes it (std::exp does not
// vectorize without -ffast-math): 2^n · p(r) with r = x - n·ln2 in [-ln2/2, ln2/2] and a degree-6
// polynomial; relative error below 2e-7. Results below 2^-126 flush to 0 (g is negligible there).
inline float expNonPositive(float x) {
  x = std::max(x, -87.0f);
  const float n = std::floor(x * 1.44269504f + 0.5f);
  float r = x - n * 0.693145752f;  // ln2 in two parts (Cody–Waite) keeps r exact
  r -= n * 1.42860677e-6f;
  float p = 1.0f / 720;
  p = p * r + 1.0f / 120;
  p = p * r + 1.0f / 24;
  p = p * r + 1.0f / 6;
  p = p * r + 0.5f;
  p = p * r + 1.0f;
  p = p * r + 1.0f;
  const int32_t bits = (int32_t(n) + 127) << 23;
  return p * std::bit_cast<float>(bits);
}

template <bool Exponential>
inline float flux(float difference, float inverseKSquared) {
  const float ratio = difference * difference * inverseKSquared;
  const float conductance = Exponential ? expNonPositive(-ratio) : 1.0f / (1.0f + ratio);
  return conductance * difference;
}

// One explicit step for one slice: target (box targetXY at slice z) from the previous level's
// slices below/here/above (box sourceXY), clamping to sourceXY, which equals clamping to the
// volume (see compute()).
template <bool Exponential>
void diffuseSlice(const float* below, const float* here, const float* above, const Box& sourceXY, float* target,
                  const Box& targetXY, float dt, float inverseKSquared, float* padded) {
  const int64_t sourceWidth = sourceXY.size().x;
  const int64_t width = targetXY.size().x;
  for (int64_t y = targetXY.lower.y; y < targetXY.upper.y; ++y) {
    const int64_t row = y - sourceXY.lower.y;
    const int64_t rowSouth = std::max(y - 1, sourceXY.lower.y) - sourceXY.lower.y;
    const int64_t rowNorth = std::min(y + 1, sourceXY.upper.y - 1) - sourceXY.lower.y;
    const int64_t shift = targetXY.lower.x - sourceXY.lower.x;
    const float* hereRow = here + row * sourceWidth;
    for (int64_t i = 0; i < width + 2; ++i)
      padded[i] = hereRow[std::clamp<int64_t>(shift - 1 + i, 0, sourceWidth - 1)];
    const float* center = padded + 1;
    const float* south = here + rowSouth * sourceWidth + shift;
    const float* north = here + rowNorth * sourceWidth + shift;
    const float* down = below + row * sourceWidth + shift;
    const float* up = above + row * sourceWidth + shift;
    float* result = target + (y - targetXY.lower.y) * width;
    for (int64_t i = 0; i < width; ++i) {
      const float value = center[i];
      float sum = flux<Exponential>(center[i - 1] - value, inverseKSquared);
      sum += flux<Exponential>(center[i + 1] - value, inverseKSquared);
      sum += flux<Exponential>(south[i] - value, inverseKSquared);
      sum += flux<Exponential>(north[i] - value, inverseKSquared);
      sum += flux<Exponential>(down[i] - value, inverseKSquared);
      sum += flux<Exponential>(up[i] - value, inverseKSquared);
      result[i] = value + dt * sum;
    }
  }
}

Box planeOf(const Box& box) { return {{box.lower.x, box.lower.y, 0}, {box.upper.x, box.upper.y, 1}}; }
}  // namespace

void Diffusion::compute(const ConstBlock& input, const Block& output) const {
  if (exponential_) run<true>(input, output);
  else run<false>(input, output);
}

// Streams slices through the iterations: level k (1..n) of slice z is computed from level k-1 of
// slices z-1, z, z+1, each level keeping a ring of its last 3 slices, so no volume-sized
// temporary exists. Level k covers the output box grown by n - k, clipped to the input box (the
// volume there); its neighbors lie in level k-1's box or outside the volume, where clamping to
// that box equals clamping to the volume. Hence bricks equal the whole volume bit for bit.
template <bool Exponential>
void Diffusion::run(const ConstBlock& input, const Block& output) const {
  const Box& in = input.box;
  const Box& out = output.box;
  if (out.empty()) return;
  const int levels = iterations_;
  std::vector<Box> planes(size_t(levels + 1));
  std::vector<int64_t> offsets(size_t(levels + 1), 0);
  int64_t ringFloats = 0;
  for (int level = 0; level <= levels; ++level) {
    int64_t reach = levels - level;
    planes[size_t(level)] = planeOf(level == 0 ? in : out.grown({reach, reach, reach}).intersected(in));
    offsets[size_t(level)] = ringFloats;
    if (level > 0 && level < levels) ringFloats += 3 * planes[size_t(level)].voxelCount();
  }
  const int64_t rowFloats = planes[0].size().x + 2;
  const int64_t slices = out.size().z;
  const int64_t runs = std::clamp<int64_t>(slices / std::max<int64_t>(16, 2 * levels), 1, 2 * int64_t(threadCount()));
  parallelFor(0, runs, 1, [&](int64_t runBegin, int64_t runEnd) {
    float* rings = detail::scratch(detail::ScratchSlot::Ring, size_t(std::max<int64_t>(ringFloats, 1)));
    float* padded = detail::scratch(detail::ScratchSlot::Row, size_t(rowFloats));
    std::vector<int64_t> next(size_t(levels + 1));
    for (int64_t run = runBegin; run < runEnd; ++run) {
      const int64_t z0 = out.lower.z + slices * run / runs, z1 = out.lower.z + slices * (run + 1) / runs;
      for (int level = 1; level <= levels; ++level)
        next[size_t(level)] = std::max(z0 - (levels - level), in.lower.z);
      // Level `level`'s slice z: the input itself at level 0, else its ring slot.
      auto sliceOf = [&](int level, int64_t z) -> const float* {
        if (level == 0) return &input.at(in.lower.x, in.lower.y, z);
        return rings + offsets[size_t(level)] + ((z - in.lower.z) % 3) * planes[size_t(level)].voxelCount();
      };
      auto computeSlice = [&](int level, int64_t z) {
        const float* below = sliceOf(level - 1, std::max(z - 1, in.lower.z));
        const float* here = sliceOf(level - 1, z);
        const float* above = sliceOf(level - 1, std::min(z + 1, in.upper.z - 1));
        float* target = level == levels ? &output.at(out.lower.x, out.lower.y, z) : const_cast<float*>(sliceOf(level, z));
        diffuseSlice<Exponential>(below, here, above, planes[size_t(level - 1)], target, planes[size_t(level)], dt_,
                                  inverseConductanceSquared_, padded);
      };
      // Makes level `level` hold slices up to `z`, computing lower levels first as needed.
      auto ensure = [&](auto& self, int level, int64_t z) -> void {
        for (int64_t& slice = next[size_t(level)]; slice <= z; ++slice) {
          if (level > 1) self(self, level - 1, std::min(slice + 1, in.upper.z - 1));
          computeSlice(level, slice);
        }
      };
      ensure(ensure, levels, z1 - 1);
    }
  });
}

}  // namespace fathom
