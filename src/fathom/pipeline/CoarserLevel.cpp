#include "fathom/pipeline/CoarserLevel.h"

#include <algorithm>
#include <cmath>

#include "fathom/core/Error.h"
#include "fathom/ops/OperationRegistry.h"

namespace fathom {

namespace {

double scaledLength(const ParamSpec& spec, double value, int factor) {
  double scaled = value / factor;
  if (spec.type == ParamType::Integer) {
    scaled = spec.oddOnly ? 2 * std::round((scaled - 1) / 2) + 1 : std::round(scaled);
    return std::clamp(scaled, spec.minimum, spec.maximum);
  }
  // An exclusive minimum (sigma > 0) is never reached by dividing a valid value.
  return std::min(scaled, spec.maximum);
}

bool isTrue(const ParamMap& params, const ParamSpec* spec, const std::string& name) {
  if (auto found = params.find(name); found != params.end())
    if (const bool* flag = std::get_if<bool>(&found->second)) return *flag;
  const bool* fallback = spec ? std::get_if<bool>(&spec->defaultValue) : nullptr;
  return fallback && *fallback;
}

}  // namespace

TransferStep atCoarserLevel(const TransferStep& step, int factor) {
  if (factor < 1) throw ParameterError("coarser level: factor must be at least 1 (got " + std::to_string(factor) + ")");
  const OperationInfo* info = findOperation(step.op);
  if (!info || factor == 1) return step;
  auto specNamed = [&](const std::string& name) -> const ParamSpec* {
    for (const ParamSpec& spec : info->params)
      if (spec.name == name) return &spec;
    return nullptr;
  };
  TransferStep coarse = step;
  bool anyOptionalGiven = false;
  for (const ParamSpec& spec : info->params) anyOptionalGiven |= spec.optional && step.params.count(spec.name) != 0;
  bool firstAlternativeDone = false;
  for (const ParamSpec& spec : info->params) {
    if (!spec.voxelLength) continue;
    if (!spec.voxelLengthUnless.empty() && isTrue(step.params, specNamed(spec.voxelLengthUnless), spec.voxelLengthUnless))
      continue;
    auto given = step.params.find(spec.name);
    const ParamValue* value = given != step.params.end() ? &given->second : nullptr;
    if (!value && spec.optional) {
      if (anyOptionalGiven || firstAlternativeDone) continue;
      firstAlternativeDone = true;
    }
    if (!value) value = &spec.defaultValue;
    if (const double* number = std::get_if<double>(value)) coarse.params[spec.name] = scaledLength(spec, *number, factor);
  }
  return coarse;
}

Chain atCoarserLevel(const Chain& chain, int factor) {
  Chain coarse = chain;
  for (TransferStep& step : coarse.steps) step = atCoarserLevel(step, factor);
  for (ChannelChain& channel : coarse.channels)
    for (TransferStep& step : channel.steps) step = atCoarserLevel(step, factor);
  return coarse;
}

}  // namespace fathom
