#include "fathom/ops/Dilate.h"

#include <algorithm>

#include "fathom/ops/LinePass.h"

namespace fathom {

const OperationInfo& Dilate::describe() {
  static const OperationInfo info{
      "dilate",
      OperationKind::Neighborhood,
      "grey-scale dilate: maximum of the size x size x size neighborhood",
      {ParamSpec{.name = "size", .type = ParamType::Integer, .defaultValue = 3.0, .minimum = 1, .maximum = 31,
                 .oddOnly = true, .unit = "voxels", .help = "edge length of the cube"}}};
  return info;
}

Dilate::Dilate(ParamSet params, const SourceInfo&) : size_(params.integer("size")) { params_ = std::move(params); }

void Dilate::compute(const ConstBlock& input, const Block& output) const {
  const int64_t taps = size_;
  detail::separablePasses(input, output, radius(), [&](int) {
    return [taps](const float* const* tapRows, float* out, int64_t width) {
      for (int64_t i = 0; i < width; ++i) out[i] = tapRows[0][i];
      for (int64_t d = 1; d < taps; ++d) {
        const float* row = tapRows[d];
        for (int64_t i = 0; i < width; ++i) out[i] = std::max(out[i], row[i]);
      }
    };
  });
}

}  // namespace fathom
