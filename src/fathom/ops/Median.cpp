#include "fathom/ops/Median.h"

#include <algorithm>
#ifdef __AVX512F__
#include <immintrin.h>
#endif
#include <set>
#include <vector>

#include "fathom/core/Parallel.h"
#include "fathom/ops/Lanes.h"
#include "fathom/ops/RowPadding.h"
#include "fathom/ops/Scratch.h"

namespace fathom {

const OperationInfo& Median::describe() {
  static const OperationInfo info{
      "median",
      OperationKind::Neighborhood,
      "median of the size x size x size neighborhood (removes shot noise, keeps edges)",
      {ParamSpec{.name = "size", .type = ParamType::Integer, .defaultValue = 3.0, .minimum = 3, .maximum = 7,
                 .oddOnly = true, .unit = "voxels", .voxelLength = true, .help = "edge length of the cube: 3, 5 or 7"}}};
  return info;
}

namespace {
using detail::Lanes;  // Lanes.h: the compiler cannot prove that slots of a plain array never alias
using detail::lanes;

inline Lanes minimum(Lanes a, Lanes b) {
#ifdef __AVX512F__
  return _mm512_min_ps(a, b);
#else
  return a < b ? a : b;
#endif
}
inline Lanes maximum(Lanes a, Lanes b) {
#ifdef __AVX512F__
  return _mm512_max_ps(a, b);
#else
  return a < b ? b : a;
#endif
}

// Runs the network on `Groups` groups of 16 lanes side by side (independent chains keep the
// pipelines busy); values[slot][group].
template <int Groups>
inline void runNetwork(const std::vector<uint32_t>& pairs, Lanes (*values)[Groups]) {
  for (size_t index = 0; index < pairs.size(); index += 2) {
    Lanes* low = values[pairs[index]];
    Lanes* high = values[pairs[index + 1]];
    for (int group = 0; group < Groups; ++group) {
      const Lanes a = low[group], b = high[group];
      low[group] = minimum(a, b);
      high[group] = maximum(a, b);
    }
  }
}

// Wire contents while folding the padding away: a slot holding a real value, or a constant.
constexpr int minusInfinity = -1, plusInfinity = -2;
}  // namespace

Median::Median(ParamSet params, const SourceInfo&) : size_(params.integer("size")) {
  params_ = std::move(params);
  const int count = size_ * size_ * size_;
  int wires = 1;
  while (wires < count) wires *= 2;
  // Pad with as many -inf below as +inf above (one more +inf when odd): the median of the real
  // values is then wire (count - 1) / 2 + padBelow of the sorted wires.
  const int padBelow = (wires - count) / 2;
  const int target = (count - 1) / 2 + padBelow;
  std::vector<int> content(static_cast<size_t>(wires));
  for (int wire = 0; wire < wires; ++wire)
    content[size_t(wire)] = wire < count ? wire : wire < count + padBelow ? minusInfinity : plusInfinity;
  // Batcher's odd-even merge sort; comparators touching a constant only move wires around.
  std::vector<CompareExchange> forward;
  for (int p = 1; p < wires; p <<= 1)
    for (int k = p; k >= 1; k >>= 1)
      for (int j = k % p; j <= wires - 1 - k; j += 2 * k)
        for (int i = 0; i <= std::min(k - 1, wires - j - k - 1); ++i) {
          if ((i + j) / (2 * p) != (i + j + k) / (2 * p)) continue;
          int& low = content[size_t(i + j)];
          int& high = content[size_t(i + j + k)];
          if (low >= 0 && high >= 0) {
            forward.push_back({uint16_t(low), uint16_t(high)});
          } else if (low == plusInfinity || high == minusInfinity) {
            std::swap(low, high);
          }
        }
  medianSlot_ = content[size_t(target)];
  // Keep only what the median depends on, walking backwards from it.
  std::vector<bool> needed(size_t(count), false);
  needed[size_t(medianSlot_)] = true;
  for (auto exchange = forward.rbegin(); exchange != forward.rend(); ++exchange) {
    if (!needed[exchange->low] && !needed[exchange->high]) continue;
    needed[exchange->low] = needed[exchange->high] = true;
    network_.push_back(*exchange);
  }
  std::reverse(network_.begin(), network_.end());
  for (const CompareExchange& exchange : network_) {
    pairs_.push_back(exchange.low);
    pairs_.push_back(exchange.high);
  }
}

void Median::compute(const ConstBlock& input, const Block& output) const {
  // Two groups (32 voxels) per network pass where the working set stays in L1; one for 7³.
  if (size_ == 7) computeGroups<1>(input, output);
  else computeGroups<2>(input, output);
}

template <int Groups>
void Median::computeGroups(const ConstBlock& input, const Block& output) const {
  const Box& in = input.box;
  const Box& out = output.box;
  if (out.empty()) return;
  const int64_t half = size_ / 2, size = size_;
  const int64_t width = out.size().x, inHeight = in.size().y;
  constexpr int64_t step = lanes * Groups;
  // Input rows padded along x by clamping, long enough for the last groups of lanes.
  const int64_t steps = (width + step - 1) / step;
  const int64_t paddedWidth = steps * step + 2 * half;
  const int64_t paddedSlice = paddedWidth * inHeight;
  const int64_t slices = out.size().z;
  const int64_t runs = std::clamp<int64_t>(slices / 8, 1, 4 * int64_t(threadCount()));
  parallelFor(0, runs, 1, [&](int64_t runBegin, int64_t runEnd) {
    float* ring = detail::scratch(detail::ScratchSlot::Ring, size_t(size * paddedSlice));
    Lanes values[343][Groups];
    std::vector<const float*> rows(size_t(size * size));
    for (int64_t run = runBegin; run < runEnd; ++run) {
      const int64_t z0 = out.lower.z + slices * run / runs, z1 = out.lower.z + slices * (run + 1) / runs;
      auto slot = [&](int64_t z) { return ring + ((z - in.lower.z) % size) * paddedSlice; };
      int64_t next = std::max(z0 - half, in.lower.z);
      for (int64_t z = z0; z < z1; ++z) {
        for (const int64_t last = std::min(z + half, in.upper.z - 1); next <= last; ++next) {
          float* target = slot(next);
          for (int64_t y = in.lower.y; y < in.upper.y; ++y) {
            const float* row = &input.at(in.lower.x, y, next);
            float* padded = target + (y - in.lower.y) * paddedWidth;
            detail::padRow(row, in.size().x, out.lower.x - half - in.lower.x, paddedWidth, padded);
          }
        }
        for (int64_t y = out.lower.y; y < out.upper.y; ++y) {
          for (int64_t dz = 0; dz < size; ++dz)
            for (int64_t dy = 0; dy < size; ++dy) {
              const int64_t sourceY = std::clamp(y + dy - half, in.lower.y, in.upper.y - 1) - in.lower.y;
              rows[size_t(dz * size + dy)] = slot(std::clamp(z + dz - half, in.lower.z, in.upper.z - 1)) + sourceY * paddedWidth;
            }
          float* result = &output.at(out.lower.x, y, z);
          for (int64_t x0 = 0; x0 < width; x0 += step) {
            int element = 0;
            for (int64_t row = 0; row < size * size; ++row)
              for (int64_t dx = 0; dx < size; ++dx, ++element)
                for (int group = 0; group < Groups; ++group)
                  values[element][group] = detail::loadLanes(rows[size_t(row)] + x0 + dx + group * lanes);
            runNetwork<Groups>(pairs_, values);
            alignas(64) float median[step];
            for (int group = 0; group < Groups; ++group)
              detail::storeLanes(median + group * lanes, values[medianSlot_][group]);
            const int64_t valid = std::min<int64_t>(step, width - x0);
            std::copy(median, median + valid, result + x0);
          }
        }
      }
    }
  });
}

}  // namespace fathom
