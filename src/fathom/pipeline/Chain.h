#pragma once
// What the engine evaluates: the ordered image-processing steps, optional groups for hybrid
// evaluation, and the channels that have steps of their own. The transfer-function document
// (document/TransferFunction.h) holds a chain with its coloring and render settings; the
// pipeline knows only the chain.
#include <nlohmann/json_fwd.hpp>

#include <string>
#include <string_view>
#include <vector>

#include "fathom/ops/Parameter.h"

namespace fathom {

struct TransferStep {
  std::string op;     // operation name from the registry ("median", "gaussian", ...)
  ParamMap params;    // only the parameters given; defaults are filled when the step is built
  bool enabled = true;  // a disabled step is skipped (and does not change cache keys)
  friend bool operator==(const TransferStep&, const TransferStep&) = default;
};

// A channel of a multi-channel volume whose steps are its own (not the chain's `steps`).
struct ChannelChain {
  int channel = 0;
  std::vector<TransferStep> steps;
  friend bool operator==(const ChannelChain&, const ChannelChain&) = default;
};

struct Chain {
  std::vector<TransferStep> steps;
  // Hybrid evaluation: each group lists consecutive step indices materialized together; empty =
  // let the cost model decide. Groups apply to `steps`, not to a channel's own steps.
  std::vector<std::vector<int>> groups;
  std::vector<ChannelChain> channels;

  // The steps that apply to `channel` (its own list when it has one, otherwise `steps`).
  const std::vector<TransferStep>& stepsFor(int channel) const;
  std::vector<TransferStep>& mutableStepsFor(int channel);
  bool hasOwnSteps(int channel) const { return &stepsFor(channel) != &steps; }
  friend bool operator==(const Chain&, const Chain&) = default;
};

// Checks one step against its operation's ParamSpecs without building it; errors are
// ParameterErrors at `jsonPath` ("/steps/2") naming the parameter ("/steps/2/sigma: ...").
void validateStep(const TransferStep& step, const std::string& jsonPath);

// The command line's --step: "gaussian:sigma=1.5,physical=true", "median" or
// "intensity_map:points=[[0,0],[100,1]]" (also "points=0:0;100:1"). Values are read by the
// parameter's declared type (numbers, booleans, choice names, control points). Throws
// ParameterError naming the argument and the parameter.
TransferStep parseStepArgument(std::string_view argument);

// The inverse of parseStepArgument, for messages and --stats ("gaussian:sigma=1.5").
std::string formatStep(const TransferStep& step);

// JSON form of one parameter value (numbers, booleans, names, [[in, out], ...]); whole numbers
// print as integers so documents stay readable ("size": 3, not 3.0).
nlohmann::json toJson(const ParamValue& value);

}  // namespace fathom
