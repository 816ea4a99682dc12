#include "fathom/ops/Unsharp.h"

#include "fathom/core/Parallel.h"

namespace fathom {

const OperationInfo& Unsharp::describe() {
  static const OperationInfo info{
      "unsharp",
      OperationKind::Neighborhood,
      "unsharp masking: k * V + (1 - k) * mean(V); k > 1 sharpens, k < 1 smooths",
      {ParamSpec{.name = "k", .type = ParamType::Number, .defaultValue = 2.0, .minimum = 0, .maximum = 16,
                 .help = "weight of the original volume"},
       ParamSpec{.name = "size", .type = ParamType::Integer, .defaultValue = 3.0, .minimum = 3, .maximum = 31,
                 .oddOnly = true, .unit = "voxels", .help = "edge length of the mean filter's cube"}}};
  return info;
}

Unsharp::Unsharp(ParamSet params, const SourceInfo& source)
    : k_(float(params.number("k"))), mean_(ParamSet(ParamMap{{"size", double(params.integer("size"))}}), source) {
  params_ = std::move(params);
}

void Unsharp::compute(const ConstBlock& input, const Block& output) const {
  mean_.compute(input, output);
  const Box& out = output.box;
  const int64_t width = out.size().x;
  const float k = k_, rest = 1.0f - k_;
  parallelFor(out.lower.z, out.upper.z, 1, [&](int64_t z0, int64_t z1) {
    for (int64_t z = z0; z < z1; ++z)
      for (int64_t y = out.lower.y; y < out.upper.y; ++y) {
        const float* source = &input.at(out.lower.x, y, z);
        float* target = &output.at(out.lower.x, y, z);
        for (int64_t i = 0; i < width; ++i) target[i] = k * source[i] + rest * target[i];
      }
  });
}

}  // namespace fathom
