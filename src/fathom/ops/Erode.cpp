#include "fathom/ops/Erode.h"

#include <algorithm>

#include "fathom/ops/CubeExtremum.h"

namespace fathom {

const OperationInfo& Erode::describe() {
  static const OperationInfo info{
      "erode",
      OperationKind::Neighborhood,
      "grey-scale erode: minimum of the size x size x size neighborhood",
      {ParamSpec{.name = "size", .type = ParamType::Integer, .defaultValue = 3.0, .minimum = 1, .maximum = 31,
                 .oddOnly = true, .unit = "voxels", .voxelLength = true, .help = "edge length of the cube"}}};
  return info;
}

Erode::Erode(ParamSet params, const SourceInfo&) : size_(params.integer("size")) { params_ = std::move(params); }

void Erode::compute(const ConstBlock& input, const Block& output) const {
  detail::cubeExtremum(input, output, radius(), size_, [](float a, float b) { return std::min(a, b); });
}

}  // namespace fathom
