#include "fathom/ops/Dilate.h"

#include <algorithm>

#include "fathom/ops/CubeExtremum.h"

namespace fathom {

const OperationInfo& Dilate::describe() {
  static const OperationInfo info{
      "dilate",
      OperationKind::Neighborhood,
      "grey-scale dilate: maximum of the size x size x size neighborhood",
      {ParamSpec{.name = "size", .type = ParamType::Integer, .defaultValue = 3.0, .minimum = 1, .maximum = 31,
                 .oddOnly = true, .unit = "voxels", .voxelLength = true, .help = "edge length of the cube"}}};
  return info;
}

Dilate::Dilate(ParamSet params, const SourceInfo&) : size_(params.integer("size")) { params_ = std::move(params); }

void Dilate::compute(const ConstBlock& input, const Block& output) const {
  detail::cubeExtremum(input, output, radius(), size_, [](float a, float b) { return std::max(a, b); });
}

}  // namespace fathom
