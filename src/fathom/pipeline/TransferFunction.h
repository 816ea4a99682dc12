#pragma once
// The transfer-function document: the ordered image-processing steps, optional groups for hybrid
// evaluation, the coloring step and the render settings (docs/transfer-function-format.md,
// schema/transfer-function.schema.json). This is plain data; the engine (Session) evaluates it.
//
// The coloring and render sections belong to the render module: the parser checks them with
// readColoringSettings / readRenderSettings (render/RenderSettingsJson.h) and keeps them as the
// JSON objects given (null when absent); consumers read them with the same functions and write
// them with toJson(ColoringSettings) / toJson(RenderSettings). So this module never decides
// their fields.
#include <nlohmann/json.hpp>

#include <filesystem>
#include <optional>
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

// Per-channel settings of a multi-channel volume; `steps` absent means "the document's steps".
struct ChannelSettings {
  int channel = 0;
  bool enabled = true;
  std::optional<std::vector<TransferStep>> steps;
  nlohmann::json coloring;  // null = the document's coloring
  friend bool operator==(const ChannelSettings&, const ChannelSettings&) = default;
};

struct TransferFunction {
  static constexpr int currentVersion = 1;

  std::vector<TransferStep> steps;
  // Hybrid evaluation: each group lists consecutive step indices materialized together; empty =
  // let the cost model decide.
  std::vector<std::vector<int>> groups;
  nlohmann::json coloring;  // null when the document has none
  nlohmann::json render;    // null when the document has none
  std::vector<ChannelSettings> channels;

  // The steps that apply to `channel` (its own list when it has one, otherwise `steps`).
  const std::vector<TransferStep>& stepsFor(int channel) const;
  std::vector<TransferStep>& mutableStepsFor(int channel);
  friend bool operator==(const TransferFunction&, const TransferFunction&) = default;
};

// Reads a document of any known version (older ones are migrated, see
// docs/transfer-function-format.md). Throws ParameterError naming the JSON path of the first
// problem ("/steps/2/sigma: ..."): unknown keys, wrong types, unknown operations, parameters
// outside their ParamSpec, groups that are not consecutive. `source` prefixes messages (a file).
TransferFunction parseTransferFunction(const nlohmann::json& document, const std::string& source = "");
TransferFunction readTransferFunction(const std::filesystem::path& path);

// The current-version document; parseTransferFunction(toJson(tf)) == tf.
nlohmann::json toJson(const TransferFunction& transferFunction);
void writeTransferFunction(const TransferFunction& transferFunction, const std::filesystem::path& path,
                           bool overwrite);

// Brings an older document to the current version (a no-op for current ones); throws
// ParameterError for versions newer than this build knows.
nlohmann::json migrateTransferFunction(nlohmann::json document);

// Checks one step against its operation's ParamSpecs without building it; errors are prefixed
// with `jsonPath` ("/steps/2") and name the parameter ("/steps/2/sigma: ...").
void validateStep(const TransferStep& step, const std::string& jsonPath);

// The command line's --step: "gaussian:sigma=1.5,physical=true", "median" or
// "intensity_map:points=[[0,0],[100,1]]" (also "points=0:0;100:1"). Values are read by the
// parameter's declared type (numbers, booleans, choice names, control points). Throws
// ParameterError naming the argument and the parameter.
TransferStep parseStepArgument(std::string_view argument);

// The inverse of parseStepArgument, for messages and --stats ("gaussian:sigma=1.5").
std::string formatStep(const TransferStep& step);

// JSON form of one parameter value (numbers, booleans, names, [[in, out], ...]).
nlohmann::json toJson(const ParamValue& value);

}  // namespace fathom
