#include "fathom/ops/IntensityMap.h"

namespace fathom {

const OperationInfo& IntensityMap::describe() {
  static const OperationInfo info{
      "intensity_map",
      OperationKind::IntensityTable,
      "piecewise-linear intensity mapping through control points, constant outside them",
      {ParamSpec{.name = "points", .type = ParamType::Points, .defaultValue = ControlPoints{}, .required = true,
                 .unit = "intensity",
                 .help = "control points [[in, out], ...] with non-decreasing 'in', linear in between"}}};
  return info;
}

IntensityMap::IntensityMap(ParamSet params, const SourceInfo&) {
  const ControlPoints& points = params.points("points");
  table_ = IntensityTable(std::vector<IntensityTable::Point>(points.begin(), points.end()));
  params_ = std::move(params);
}

}  // namespace fathom
