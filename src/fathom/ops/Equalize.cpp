#include "fathom/ops/Equalize.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "fathom/core/Error.h"
#include "fathom/core/Parallel.h"

namespace fathom {

const OperationInfo& Equalize::describe() {
  static const OperationInfo info{
      "equalize",
      OperationKind::Global,
      "histogram equalization over the whole input: min + (max - min) * CDF(value)",
      {ParamSpec{.name = "bins", .type = ParamType::Integer, .defaultValue = 4096.0, .minimum = 2, .maximum = 65536,
                 .help = "number of equal histogram bins over the input's [min, max]"}}};
  return info;
}

Equalize::Equalize(ParamSet params, const SourceInfo&) : bins_(params.integer("bins")) { params_ = std::move(params); }

void Equalize::prepare(const ConstBlock& wholeInput) {
  const int64_t count = wholeInput.box.voxelCount();
  const float* values = wholeInput.data;
  // Fixed chunks (not per thread) so the result never depends on scheduling.
  const int64_t chunkCount = std::clamp<int64_t>(count / (1 << 18), 1, 256);
  auto chunkRange = [&](int64_t chunk) {
    return std::pair<int64_t, int64_t>{count * chunk / chunkCount, count * (chunk + 1) / chunkCount};
  };
  std::vector<float> chunkMin(size_t(chunkCount), std::numeric_limits<float>::infinity());
  std::vector<float> chunkMax(size_t(chunkCount), -std::numeric_limits<float>::infinity());
  parallelFor(0, chunkCount, 1, [&](int64_t c0, int64_t c1) {
    for (int64_t chunk = c0; chunk < c1; ++chunk) {
      auto [begin, end] = chunkRange(chunk);
      float low = chunkMin[size_t(chunk)], high = chunkMax[size_t(chunk)];
      for (int64_t index = begin; index < end; ++index) {
        float value = values[index];
        if (!std::isfinite(value)) continue;
        low = std::min(low, value);
        high = std::max(high, value);
      }
      chunkMin[size_t(chunk)] = low;
      chunkMax[size_t(chunk)] = high;
    }
  });
  double minimum = *std::min_element(chunkMin.begin(), chunkMin.end());
  double maximum = *std::max_element(chunkMax.begin(), chunkMax.end());
  if (!(minimum <= maximum)) {  // nothing finite
    table_ = IntensityTable();
    prepared_ = true;
    return;
  }
  if (minimum == maximum) {
    table_ = IntensityTable({{minimum, minimum}});
    prepared_ = true;
    return;
  }
  const double scale = double(bins_) / (maximum - minimum);
  std::vector<std::vector<int64_t>> histograms(static_cast<size_t>(chunkCount));
  parallelFor(0, chunkCount, 1, [&](int64_t c0, int64_t c1) {
    for (int64_t chunk = c0; chunk < c1; ++chunk) {
      auto [begin, end] = chunkRange(chunk);
      auto& histogram = histograms[size_t(chunk)];
      histogram.assign(size_t(bins_), 0);
      for (int64_t index = begin; index < end; ++index) {
        double value = values[index];
        if (!std::isfinite(value)) continue;
        auto bin = int64_t((value - minimum) * scale);
        ++histogram[size_t(std::clamp<int64_t>(bin, 0, bins_ - 1))];
      }
    }
  });
  std::vector<int64_t> total(size_t(bins_), 0);
  for (const auto& histogram : histograms)
    for (int bin = 0; bin < bins_; ++bin) total[size_t(bin)] += histogram[size_t(bin)];
  int64_t finiteCount = 0;
  for (int64_t binCount : total) finiteCount += binCount;
  std::vector<IntensityTable::Point> points(static_cast<size_t>(bins_));
  const double width = (maximum - minimum) / double(bins_);
  int64_t cumulative = 0;
  for (int bin = 0; bin < bins_; ++bin) {
    cumulative += total[size_t(bin)];
    double cdf = double(cumulative) / double(finiteCount);
    points[size_t(bin)] = {minimum + (bin + 0.5) * width, minimum + (maximum - minimum) * cdf};
  }
  table_ = IntensityTable(std::move(points));
  prepared_ = true;
}

void Equalize::compute(const ConstBlock& input, const Block& output) const {
  if (!prepared_) throw Error("equalize: compute() called before prepare() (the engine must give it the whole input)");
  TableOperation::compute(input, output);
}

}  // namespace fathom
