#include "fathom/ops/Diffusion.h"

#include <algorithm>
#include <limits>
#include <cstdint>
#include <cmath>
#include <vector>

#include "fathom/core/Parallel.h"
#include "fathom/ops/Lanes.h"
#include "fathom/ops/RowPadding.h"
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
      // At most FLT_MAX: a vanishing conductance (1e-30) made it infinite, and a flat region's
      // 0 * inf a NaN that spread through the volume; FLT_MAX stops all flow, as the limit does.
      inverseConductanceSquared_(float(std::min(1.0 / (params.number("conductance") * params.number("conductance")),
                                                double(std::numeric_limits<float>::max())))),
      exponential_(params.choice("function") == "exp") {
  params_ = std::move(params);
}

namespace {
using detail::Lanes;
using detail::lanes;
using IntLanes = int32_t __attribute__((vector_size(lanes * sizeof(int32_t))));

// exp(x) for x <= 0: 2^n · p(r) with n = round(x / ln2) (by the 1.5·2^23 trick, which also
// leaves n in the low mantissa bits), r = x - n·ln2 in [-ln2/2, ln2/2] (ln2 in two parts) and a
// degree-6 polynomial; relative error below 2e-7. Below 2^-126 the result flushes to 0.
inline Lanes expNonPositive(Lanes x) {
  const Lanes floor = Lanes{} - 87.0f;
  x = x < floor ? floor : x;
  const Lanes shifter = Lanes{} + 12582912.0f;
  const Lanes shifted = x * 1.44269504f + shifter;
  const Lanes n = shifted - shifter;
  Lanes r = x - n * 0.693145752f;
  r -= n * 1.42860677e-6f;
  Lanes p = Lanes{} + 1.0f / 720;
  p = p * r + 1.0f / 120;
  p = p * r + 1.0f / 24;
  p = p * r + 1.0f / 6;
  p = p * r + 0.5f;
  p = p * r + 1.0f;
  p = p * r + 1.0f;
  const IntLanes exponent = (IntLanes(shifted) - 0x4B400000 + 127) << 23;  // vector casts keep the bits
  return p * Lanes(exponent);
}

template <bool Exponential>
inline Lanes flux(Lanes difference, float inverseKSquared) {
  const Lanes ratio = difference * difference * inverseKSquared;
  if constexpr (Exponential) return expNonPositive(-ratio) * difference;
  else return difference / (1.0f + ratio);
}

// One explicit step for one slice: target (box targetXY at slice z) from the previous level's
// slices below/here/above (box sourceXY), clamping to sourceXY, which equals clamping to the
// volume (see run()). `padded` holds one row plus clamped neighbors and room for a whole last
// group; `tail` holds 6 groups for the last, partial group of a row.
template <bool Exponential>
void diffuseSlice(const float* below, const float* here, const float* above, const Box& sourceXY, float* target,
                  const Box& targetXY, float dt, float inverseKSquared, float* padded, float* tail) {
  const int64_t sourceWidth = sourceXY.size().x;
  const int64_t width = targetXY.size().x;
  const int64_t shift = targetXY.lower.x - sourceXY.lower.x;
  const int64_t groups = (width + lanes - 1) / lanes;
  for (int64_t y = targetXY.lower.y; y < targetXY.upper.y; ++y) {
    const int64_t row = y - sourceXY.lower.y;
    const int64_t rowSouth = std::max(y - 1, sourceXY.lower.y) - sourceXY.lower.y;
    const int64_t rowNorth = std::min(y + 1, sourceXY.upper.y - 1) - sourceXY.lower.y;
    const float* hereRow = here + row * sourceWidth;
    detail::padRow(hereRow, sourceWidth, shift - 1, groups * lanes + 2, padded);
    const float* neighbors[4] = {here + rowSouth * sourceWidth + shift, here + rowNorth * sourceWidth + shift,
                                 below + row * sourceWidth + shift, above + row * sourceWidth + shift};
    float* result = target + (y - targetXY.lower.y) * width;
    for (int64_t group = 0; group < groups; ++group) {
      const int64_t x0 = group * lanes;
      const int64_t valid = std::min<int64_t>(lanes, width - x0);
      const float* sources[4];
      for (int k = 0; k < 4; ++k) {
        sources[k] = neighbors[k] + x0;
        if (valid < lanes) {  // the rows end here: copy what exists, the rest is ignored
          std::copy(sources[k], sources[k] + valid, tail + k * lanes);
          std::fill(tail + k * lanes + valid, tail + (k + 1) * lanes, sources[k][valid - 1]);
          sources[k] = tail + k * lanes;
        }
      }
      const Lanes value = detail::loadLanes(padded + 1 + x0);
      Lanes sum = flux<Exponential>(detail::loadLanes(padded + x0) - value, inverseKSquared);
      sum += flux<Exponential>(detail::loadLanes(padded + 2 + x0) - value, inverseKSquared);
      for (int k = 0; k < 4; ++k) sum += flux<Exponential>(detail::loadLanes(sources[k]) - value, inverseKSquared);
      const Lanes next = value + dt * sum;
      if (valid == lanes) {
        detail::storeLanes(result + x0, next);
      } else {
        alignas(64) float values[lanes];
        detail::storeLanes(values, next);
        std::copy(values, values + valid, result + x0);
      }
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
  const int64_t rowFloats = (planes[0].size().x / lanes + 1) * lanes + 2;
  const int64_t slices = out.size().z;
  const int64_t runs = std::clamp<int64_t>(slices / std::max<int64_t>(16, 2 * levels), 1, 2 * int64_t(threadCount()));
  parallelFor(0, runs, 1, [&](int64_t runBegin, int64_t runEnd) {
    float* rings = detail::scratch(detail::ScratchSlot::Ring, size_t(std::max<int64_t>(ringFloats, 1)));
    float* padded = detail::scratch(detail::ScratchSlot::Row, size_t(rowFloats));
    float* tail = detail::scratch(detail::ScratchSlot::RowB, size_t(4 * lanes));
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
                                  inverseConductanceSquared_, padded, tail);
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
