#include "fathom/ops/Threshold.h"

#include <cmath>
#include <limits>

#include "fathom/core/Error.h"
#include "fathom/core/Parallel.h"

namespace fathom {

const OperationInfo& Threshold::describe() {
  static const OperationInfo info{
      "threshold",
      OperationKind::IntensityTable,
      "keep values in [low, high]; values outside become the source volume's minimum",
      {ParamSpec{.name = "low", .type = ParamType::Number, .required = true, .unit = "intensity",
                 .help = "smallest value kept"},
       ParamSpec{.name = "high", .type = ParamType::Number, .required = true, .unit = "intensity",
                 .help = "largest value kept; >= low"}}};
  return info;
}

Threshold::Threshold(ParamSet params, const SourceInfo& source)
    : low_(params.number("low")), high_(params.number("high")), background_(float(source.min)) {
  if (high_ < low_)
    throw ParameterError("threshold: parameter 'high' = " + std::to_string(high_) + " must be >= 'low' = " +
                         std::to_string(low_));
  // The jumps sit between adjacent floats: the smallest float >= low and the one before it, the
  // largest float <= high and the one after it. No float lies strictly between, so the table
  // equals mapValue for every float input.
  constexpr float infinity = std::numeric_limits<float>::infinity();
  float first = float(low_);
  if (double(first) < low_) first = std::nextafter(first, infinity);
  float last = float(high_);
  if (double(last) > high_) last = std::nextafter(last, -infinity);
  double background = double(background_);
  if (first > last) {
    table_ = IntensityTable({{0.0, background}});  // no float is kept
  } else {
    table_ = IntensityTable({{double(std::nextafter(first, -infinity)), background},
                             {double(first), double(first)},
                             {double(last), double(last)},
                             {double(std::nextafter(last, infinity)), background}});
  }
  params_ = std::move(params);
}

namespace {
// A separate function with plain value parameters, so the compiler sees no aliasing and
// vectorizes the loop.
void keepInside(const float* __restrict source, float* __restrict target, int64_t count, float low, float high,
                float background) {
  for (int64_t x = 0; x < count; ++x) {
    const float value = source[x];
    target[x] = (value >= low) & (value <= high) ? value : background;
  }
}
}  // namespace

void Threshold::compute(const ConstBlock& input, const Block& output) const {
  const Box& out = output.box;
  const int64_t width = out.size().x;
  const float low = float(low_), high = float(high_);
  const bool exactBounds = double(low) == low_ && double(high) == high_;
  const float background = background_;
  parallelFor(out.lower.z, out.upper.z, 1, [&](int64_t z0, int64_t z1) {
    for (int64_t z = z0; z < z1; ++z)
      for (int64_t y = out.lower.y; y < out.upper.y; ++y) {
        const float* source = &input.at(out.lower.x, y, z);
        float* target = &output.at(out.lower.x, y, z);
        if (exactBounds) keepInside(source, target, width, low, high, background);
        else
          for (int64_t x = 0; x < width; ++x) target[x] = mapValue(source[x]);
      }
  });
}

}  // namespace fathom
