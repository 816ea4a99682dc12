#include "fathom/ops/DepthNormalize.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "fathom/core/Error.h"
#include "fathom/core/Parallel.h"

namespace fathom {

const OperationInfo& DepthNormalize::describe() {
  static const OperationInfo info{
      "depth_normalize",
      OperationKind::Global,
      "evens out intensity drift along z: each slice's low/high percentiles mapped onto the volume's median ones",
      {ParamSpec{.name = "low", .type = ParamType::Number, .defaultValue = 1.0, .minimum = 0, .maximum = 50,
                 .unit = "percent", .help = "lower percentile of each slice (background)"},
       ParamSpec{.name = "high", .type = ParamType::Number, .defaultValue = 99.0, .minimum = 50, .maximum = 100,
                 .unit = "percent", .help = "upper percentile of each slice (bright structures)"},
       ParamSpec{.name = "smoothing", .type = ParamType::Integer, .defaultValue = 5.0, .minimum = 1, .maximum = 255,
                 .oddOnly = true, .unit = "slices", .voxelLength = true,
                 .help = "slices whose percentiles are averaged (noise in thin slices)"}}};
  return info;
}

DepthNormalize::DepthNormalize(ParamSet params, const SourceInfo&)
    : low_(params.number("low")), high_(params.number("high")), smoothing_(params.integer("smoothing")) {
  if (!(low_ < high_))
    throw ParameterError("depth_normalize: 'low' (" + std::to_string(low_) + ") must be below 'high' (" +
                         std::to_string(high_) + ")");
  params_ = std::move(params);
}

namespace {

// numpy.percentile's default ('linear') of `values` (reordered), q in [0, 100]; NaN when empty.
double percentile(std::vector<float>& values, double q) {
  if (values.empty()) return std::nan("");
  double position = q / 100.0 * double(values.size() - 1);
  size_t below = size_t(std::floor(position));
  std::nth_element(values.begin(), values.begin() + ptrdiff_t(below), values.end());
  double lower = values[below];
  if (below + 1 >= values.size()) return lower;
  double upper = *std::min_element(values.begin() + ptrdiff_t(below) + 1, values.end());
  return lower + (upper - lower) * (position - double(below));
}

double median(std::vector<double> values) {
  std::sort(values.begin(), values.end());
  size_t middle = values.size() / 2;
  return values.size() % 2 ? values[middle] : 0.5 * (values[middle - 1] + values[middle]);
}

}  // namespace

void DepthNormalize::prepare(const ConstBlock& wholeInput) {
  const Box& box = wholeInput.box;
  const int64_t depth = box.size().z, slice = box.size().x * box.size().y;
  std::vector<double> low(static_cast<size_t>(depth)), high(static_cast<size_t>(depth));
  parallelFor(0, depth, 1, [&](int64_t z0, int64_t z1) {
    std::vector<float> values;
    for (int64_t z = z0; z < z1; ++z) {
      values.clear();
      const float* plane = wholeInput.data + z * slice;
      for (int64_t index = 0; index < slice; ++index)
        if (std::isfinite(plane[index])) values.push_back(plane[index]);
      low[size_t(z)] = percentile(values, low_);
      high[size_t(z)] = percentile(values, high_);
    }
  });
  // Slices without a finite value take their nearest neighbors' percentiles (by the smoothing).
  const int64_t half = smoothing_ / 2;
  std::vector<double> smoothLow(static_cast<size_t>(depth)), smoothHigh(static_cast<size_t>(depth));
  for (int64_t z = 0; z < depth; ++z) {
    double sumLow = 0, sumHigh = 0;
    int count = 0;
    for (int64_t other = std::max<int64_t>(0, z - half); other <= std::min(depth - 1, z + half); ++other)
      if (std::isfinite(low[size_t(other)])) sumLow += low[size_t(other)], sumHigh += high[size_t(other)], ++count;
    smoothLow[size_t(z)] = count ? sumLow / count : std::nan("");
    smoothHigh[size_t(z)] = count ? sumHigh / count : std::nan("");
  }
  std::vector<double> knownLow, knownHigh;
  for (int64_t z = 0; z < depth; ++z)
    if (std::isfinite(smoothLow[size_t(z)])) knownLow.push_back(smoothLow[size_t(z)]), knownHigh.push_back(smoothHigh[size_t(z)]);
  scale_.assign(size_t(depth), 1.0);
  offset_.assign(size_t(depth), 0.0);
  if (!knownLow.empty()) {
    const double referenceLow = median(knownLow), referenceHigh = median(knownHigh);
    for (int64_t z = 0; z < depth; ++z) {
      double pLow = smoothLow[size_t(z)], pHigh = smoothHigh[size_t(z)];
      if (!std::isfinite(pLow)) continue;  // no finite value within reach: left as it is
      double spread = pHigh - pLow;
      double scale = spread > 1e-12 * (std::fabs(pHigh) + std::fabs(pLow) + 1) ? (referenceHigh - referenceLow) / spread : 1.0;
      scale_[size_t(z)] = scale;
      offset_[size_t(z)] = referenceLow - pLow * scale;
    }
  }
  prepared_ = true;
}

void DepthNormalize::compute(const ConstBlock& input, const Block& output) const {
  if (!prepared_) throw Error("depth_normalize: compute() called before prepare() (the engine must give it the whole input)");
  const Box& out = output.box;
  const int64_t width = out.size().x;
  parallelFor(out.lower.z, out.upper.z, 1, [&](int64_t z0, int64_t z1) {
    for (int64_t z = z0; z < z1; ++z) {
      const double scale = scale_[size_t(z)], offset = offset_[size_t(z)];
      for (int64_t y = out.lower.y; y < out.upper.y; ++y) {
        const float* source = &input.at(out.lower.x, y, z);
        float* target = &output.at(out.lower.x, y, z);
        for (int64_t i = 0; i < width; ++i) target[i] = float(double(source[i]) * scale + offset);
      }
    }
  });
}

}  // namespace fathom
