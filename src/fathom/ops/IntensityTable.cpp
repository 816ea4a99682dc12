#include "fathom/ops/IntensityTable.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#ifdef __AVX512F__
#include <immintrin.h>
#endif

#include "fathom/core/Error.h"
#include "fathom/core/Parallel.h"

namespace fathom {

IntensityTable::IntensityTable(std::vector<Point> points) : points_(std::move(points)) {
  if (points_.empty()) throw ParameterError("intensity table: needs at least one point");
  for (size_t index = 0; index < points_.size(); ++index) {
    if (!std::isfinite(points_[index][0]) || !std::isfinite(points_[index][1]))
      throw ParameterError("intensity table: point " + std::to_string(index) + " is not finite");
    if (index > 0 && points_[index][0] < points_[index - 1][0])
      throw ParameterError("intensity table: 'in' values must not decrease (point " + std::to_string(index) + ")");
  }
  slopes_.resize(points_.size(), 0.0);
  for (size_t index = 0; index + 1 < points_.size(); ++index) {
    double width = points_[index + 1][0] - points_[index][0];
    slopes_[index] = width > 0 ? (points_[index + 1][1] - points_[index][1]) / width : 0.0;
  }
  double span = points_.back()[0] - points_.front()[0];
  if (points_.size() > 8 && span > 0) {
    size_t cells = points_.size() * 4;
    cellScale_ = double(cells) / span;
    cellSegment_.resize(cells + 1);
    size_t segment = 0;
    for (size_t cell = 0; cell <= cells; ++cell) {
      double start = points_.front()[0] + double(cell) / cellScale_;
      while (segment + 1 < points_.size() && points_[segment + 1][0] <= start) ++segment;
      // Rounding in `start` may overshoot by one segment; step back so the scan in segmentOf only
      // ever moves forward.
      cellSegment_[cell] = uint32_t(segment > 0 ? segment - 1 : 0);
    }
    const double step = span / double(points_.size() - 1);
    // Rows of up to 16 breakpoints take applySmall (selects, no table), so only larger tables are
    // marked; applyUniform indexes in 32 bits.
    uniform_ = points_.size() > 16 && points_.size() < (size_t(1) << 30);
    for (size_t index = 0; index < points_.size() && uniform_; ++index)
      uniform_ = std::fabs(points_[index][0] - (points_.front()[0] + step * double(index))) <= 1e-9 * span;
    if (uniform_) {
      uniformFirst_ = float(points_.front()[0]);
      uniformLast_ = float(points_.back()[0]);
      uniformScale_ = float(1.0 / step);
      uniformOutputs_.resize(points_.size());
      for (size_t index = 0; index < points_.size(); ++index) uniformOutputs_[index] = float(points_[index][1]);
    }
  }
}

ValueBound ValueBound::unbounded() {
  return {-std::numeric_limits<double>::infinity(), std::numeric_limits<double>::infinity()};
}

bool ValueBound::bounded() const { return std::isfinite(low) && std::isfinite(high) && low <= high; }

ValueBound IntensityTable::bound(ValueBound input) const {
  if (points_.empty() || !input.bounded()) return input;
  ValueBound result{std::min(apply(input.low), apply(input.high)), std::max(apply(input.low), apply(input.high))};
  for (const Point& point : points_)
    if (point[0] >= input.low && point[0] <= input.high)
      result.low = std::min(result.low, point[1]), result.high = std::max(result.high, point[1]);
  return result;
}

size_t IntensityTable::segmentOf(double value) const {
  size_t segment = 0;
  if (!cellSegment_.empty()) {
    auto cell = size_t((value - points_.front()[0]) * cellScale_);
    segment = cellSegment_[std::min(cell, cellSegment_.size() - 1)];
  }
  while (segment + 1 < points_.size() && points_[segment + 1][0] <= value) ++segment;
  return segment;
}

double IntensityTable::apply(double value) const {
  if (points_.empty()) return value;
  if (!(value >= points_.front()[0])) return std::isnan(value) ? value : points_.front()[1];
  if (value >= points_.back()[0]) return points_.back()[1];
  size_t segment = segmentOf(value);
  // Written as out + (v - in) * slope so that v == in gives out exactly (jumps are exact).
  return points_[segment][1] + (value - points_[segment][0]) * slopes_[segment];
}

void IntensityTable::apply(std::span<const float> input, std::span<float> output) const {
  const int64_t count = int64_t(std::min(input.size(), output.size()));
  parallelFor(0, count, 1 << 16, [&](int64_t begin, int64_t end) {
    applyRow(input.data() + begin, output.data() + begin, end - begin);
  });
}

namespace {
// Two breakpoints (window, simple maps): the formula of apply(double), as a loop the compiler
// vectorizes (plain parameters, no aliasing). NaN falls through both tests and stays NaN.
void applyTwoPoints(const float* __restrict input, float* __restrict output, int64_t count, double in0, double out0,
                    double in1, double out1, double slope) {
  for (int64_t index = 0; index < count; ++index) {
    const double value = input[index];
    double mapped = out0 + (value - in0) * slope;
    mapped = value < in0 ? out0 : mapped;
    mapped = value >= in1 ? out1 : mapped;
    output[index] = float(mapped);
  }
}
}  // namespace

// Up to 16 breakpoints: the segment is the last one whose inner breakpoint is <= value (a fixed
// loop over a padded copy, no branches; `capacity` the smallest of 4, 8, 16 that holds the table), then
// the formula of apply(double), so both give identical floats; NaN compares false everywhere and
// stays NaN.
template <int capacity>
void IntensityTable::applySmall(const float* __restrict input, float* __restrict output, int64_t count) const {
  double inner[capacity], starts[capacity], levels[capacity], slopes[capacity];
  const int size = int(points_.size());
  for (int index = 0; index < capacity; ++index) {
    inner[index] = index + 1 < size - 1 ? points_[size_t(index + 1)][0] : std::numeric_limits<double>::infinity();
    const size_t point = size_t(std::min(index, size - 1));
    starts[index] = points_[point][0];
    levels[index] = points_[point][1];
    slopes[index] = slopes_[point];
  }
  const double first = points_.front()[0], last = points_.back()[0];
  const double firstLevel = points_.front()[1], lastLevel = points_.back()[1];
  for (int64_t index = 0; index < count; ++index) {
    const double value = input[index];
    // Selects rather than an index: blends vectorize, gathers of doubles do not.
    double level = levels[0], start = starts[0], slope = slopes[0];
    for (int point = 0; point < capacity - 1; ++point) {
      const bool above = inner[point] <= value;
      level = above ? levels[point + 1] : level;
      start = above ? starts[point + 1] : start;
      slope = above ? slopes[point + 1] : slope;
    }
    double mapped = level + (value - start) * slope;
    mapped = value < first ? firstLevel : mapped;
    mapped = value >= last ? lastLevel : mapped;
    output[index] = float(mapped);
  }
}

// Many breakpoints (equalize's thousands): the cell grid gives a segment at most a few before the
// right one; two unconditional steps forward settle almost every value, the rare rest scans on.
void IntensityTable::applyLarge(const float* __restrict input, float* __restrict output, int64_t count) const {
  const double first = points_.front()[0], last = points_.back()[0];
  const double firstLevel = points_.front()[1], lastLevel = points_.back()[1];
  const size_t lastSegment = points_.size() - 2, lastCell = cellSegment_.size() - 1;
  for (int64_t index = 0; index < count; ++index) {
    const double value = input[index];
    if (!(value >= first && value < last)) {  // outside, or NaN
      output[index] = std::isnan(value) ? input[index] : float(value < first ? firstLevel : lastLevel);
      continue;
    }
    size_t segment = cellSegment_[std::min(size_t((value - first) * cellScale_), lastCell)];
    segment += segment < lastSegment && points_[segment + 1][0] <= value;
    segment += segment < lastSegment && points_[segment + 1][0] <= value;
    while (segment < lastSegment && points_[segment + 1][0] <= value) ++segment;
    output[index] = float(points_[segment][1] + (value - points_[segment][0]) * slopes_[segment]);
  }
}

void IntensityTable::applyUniform(const float* input, float* output, int64_t count) const {
  int64_t index = 0;
#ifdef __AVX512F__
  const float first = uniformFirst_, last = uniformLast_, scale = uniformScale_;
  const float firstLevel = float(points_.front()[1]), lastLevel = float(points_.back()[1]);
  const int32_t lastSegment = int32_t(points_.size()) - 2;
  const float* outputs = uniformOutputs_.data();
  // 16 voxels at a time, all in float: a segment's two ends come with one 8-byte gather lane, and
  // gathers are the cost here. A position in double (as this loop once had) bought nothing the
  // input's own float steps keep: the error stays within what 3 float steps of the table's
  // largest breakpoint make, and the position's conversions cost a quarter of the time.
  const __m512 firstV = _mm512_set1_ps(first), lastV = _mm512_set1_ps(last), scaleV = _mm512_set1_ps(scale);
  const __m512i lastSegmentV = _mm512_set1_epi32(lastSegment);
  const __m512i lowLanes = _mm512_setr_epi32(0, 2, 4, 6, 8, 10, 12, 14, 16, 18, 20, 22, 24, 26, 28, 30);
  const __m512i highLanes = _mm512_setr_epi32(1, 3, 5, 7, 9, 11, 13, 15, 17, 19, 21, 23, 25, 27, 29, 31);
  for (; index + 16 <= count; index += 16) {
    const __m512 value = _mm512_loadu_ps(input + index);
    const __mmask16 below = _mm512_cmp_ps_mask(value, firstV, _CMP_LT_OQ);
    const __mmask16 beyond = _mm512_cmp_ps_mask(value, lastV, _CMP_GE_OQ);
    const __m512 position = _mm512_mul_ps(_mm512_sub_ps(_mm512_min_ps(_mm512_max_ps(value, firstV), lastV), firstV), scaleV);
    const __m512i segment = _mm512_min_epi32(_mm512_cvttps_epi32(position), lastSegmentV);
    const __m512 fraction = _mm512_min_ps(_mm512_sub_ps(position, _mm512_cvtepi32_ps(segment)), _mm512_set1_ps(1.0f));
    const __m512 pairsLow = _mm512_castpd_ps(_mm512_i32gather_pd(_mm512_castsi512_si256(segment), reinterpret_cast<const double*>(outputs), 4));
    const __m512 pairsHigh = _mm512_castpd_ps(_mm512_i32gather_pd(_mm512_extracti32x8_epi32(segment, 1), reinterpret_cast<const double*>(outputs), 4));
    const __m512 start = _mm512_permutex2var_ps(pairsLow, lowLanes, pairsHigh);
    const __m512 end = _mm512_permutex2var_ps(pairsLow, highLanes, pairsHigh);
    __m512 level = _mm512_fmadd_ps(fraction, _mm512_sub_ps(end, start), start);
    level = _mm512_mask_blend_ps(below, level, _mm512_set1_ps(firstLevel));
    level = _mm512_mask_blend_ps(beyond, level, _mm512_set1_ps(lastLevel));
    level = _mm512_mask_blend_ps(_mm512_cmp_ps_mask(value, value, _CMP_UNORD_Q), level, value);  // NaN stays NaN
    _mm512_storeu_ps(output + index, level);
  }
#endif
  for (; index < count; ++index) output[index] = uniformValue(input[index]);
}

// The same steps as the vector loop above, one value at a time, so that both give the same bits.
float IntensityTable::uniformValue(float value) const {
  const float first = uniformFirst_, last = uniformLast_;
  const int32_t lastSegment = int32_t(points_.size()) - 2;
  // Written so that NaN clamps to the first breakpoint (std::max would keep it, and index with it).
  float clamped = value >= first ? value : first;
  clamped = clamped <= last ? clamped : last;
  const float position = (clamped - first) * uniformScale_;
  const int32_t segment = std::min(int32_t(position), lastSegment);
  const float start = uniformOutputs_[size_t(segment)], end = uniformOutputs_[size_t(segment) + 1];
  // Where rounding puts the position a hair across a breakpoint, the neighboring segment's line
  // continues to it: the function is continuous there, so the level is still right. Past the last
  // breakpoint's position (rounding again) the fraction stops at 1, so no level leaves the table's
  // range.
  float level = std::fma(std::min(position - float(segment), 1.0f), end - start, start);
  level = value < first ? float(points_.front()[1]) : level;
  level = value >= last ? float(points_.back()[1]) : level;
  return value != value ? value : level;
}

void IntensityTable::applyRow(const float* input, float* output, int64_t count) const {
  const size_t size = points_.size();
  if (size == 2) {
    applyTwoPoints(input, output, count, points_[0][0], points_[0][1], points_[1][0], points_[1][1], slopes_[0]);
    return;
  }
  if (size == 0) {
    std::copy(input, input + count, output);
    return;
  }
  if (size > 16) {
    if (cellSegment_.empty()) {  // all breakpoints at one value: a step
      for (int64_t index = 0; index < count; ++index) output[index] = apply(input[index]);
      return;
    }
    if (uniform_) applyUniform(input, output, count);
    else applyLarge(input, output, count);
    return;
  }
  if (size <= 5) applySmall<4>(input, output, count);
  else if (size <= 9) applySmall<8>(input, output, count);
  else applySmall<16>(input, output, count);
}

IntensityTable IntensityTable::compose(const IntensityTable& first, const IntensityTable& second) {
  if (first.isIdentity()) return second;
  if (second.isIdentity()) return first;
  const auto& a = first.points_;
  const auto& b = second.points_;
  std::vector<Point> result;
  result.reserve(a.size() + b.size() * 2);
  for (size_t index = 0; index < a.size(); ++index) {
    result.push_back({a[index][0], second.apply(a[index][1])});
    if (index + 1 == a.size() || a[index + 1][0] == a[index][0]) continue;
    // Inside segment index, `first` is linear from y0 to y1: `second`'s breakpoints strictly
    // between them become breakpoints of the composition, in the order the segment meets them.
    double x0 = a[index][0], x1 = a[index + 1][0], y0 = a[index][1], y1 = a[index + 1][1];
    if (y0 == y1) continue;
    auto emit = [&](size_t bIndex) {
      double level = b[bIndex][0];
      if (level <= std::min(y0, y1) || level >= std::max(y0, y1)) return;
      double x = x0 + (level - y0) * (x1 - x0) / (y1 - y0);
      x = std::clamp(x, x0, x1);
      result.push_back({x, b[bIndex][1]});
    };
    if (y1 > y0)
      for (size_t bIndex = 0; bIndex < b.size(); ++bIndex) emit(bIndex);
    else
      for (size_t bIndex = b.size(); bIndex-- > 0;) emit(bIndex);
  }
  return IntensityTable(std::move(result));
}

}  // namespace fathom
