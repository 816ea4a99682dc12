#include "fathom/ops/Window.h"

#include "fathom/core/Error.h"

namespace fathom {

const OperationInfo& Window::describe() {
  static const OperationInfo info{
      "window",
      OperationKind::IntensityTable,
      "stretch [low, high] linearly onto the source volume's value range, clamping outside",
      {ParamSpec{.name = "low", .type = ParamType::Number, .required = true, .unit = "intensity",
                 .help = "value mapped to the source minimum (and everything below it)"},
       ParamSpec{.name = "high", .type = ParamType::Number, .required = true, .unit = "intensity",
                 .help = "value mapped to the source maximum (and everything above it); >= low"}}};
  return info;
}

Window::Window(ParamSet params, const SourceInfo& source) {
  double low = params.number("low"), high = params.number("high");
  if (high < low)
    throw ParameterError("window: parameter 'high' = " + std::to_string(high) + " must be >= 'low' = " +
                         std::to_string(low));
  table_ = IntensityTable({{low, source.min}, {high, source.max}});
  params_ = std::move(params);
}

}  // namespace fathom
