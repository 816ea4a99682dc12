#include "fathom/ops/Unsharp.h"

namespace fathom {

const OperationInfo& Unsharp::describe() {
  static const OperationInfo info{
      "unsharp",
      OperationKind::Neighborhood,
      "unsharp masking: k * V + (1 - k) * mean(V); k > 1 sharpens, k < 1 smooths",
      {ParamSpec{.name = "k", .type = ParamType::Number, .defaultValue = 2.0, .minimum = 0, .maximum = 16,
                 .help = "weight of the original volume"},
       ParamSpec{.name = "size", .type = ParamType::Integer, .defaultValue = 3.0, .minimum = 3, .maximum = 31,
                 .oddOnly = true, .unit = "voxels", .voxelLength = true, .help = "edge length of the mean filter's cube"}}};
  return info;
}

Unsharp::Unsharp(ParamSet params, const SourceInfo& source)
    : k_(float(params.number("k"))), mean_(ParamSet(ParamMap{{"size", double(params.integer("size"))}}), source) {
  params_ = std::move(params);
}

void Unsharp::compute(const ConstBlock& input, const Block& output) const {
  const float k = k_, rest = 1.0f - k_;
  const int64_t x0 = output.box.lower.x;
  mean_.compute(input, output, [&](int64_t y, int64_t z, float* row, int64_t width) {
    const float* source = &input.at(x0, y, z);
    for (int64_t i = 0; i < width; ++i) row[i] = k * source[i] + rest * row[i];
  });
}

}  // namespace fathom
