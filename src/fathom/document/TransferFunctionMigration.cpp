// Upgrades older transfer-function documents to the current version, one version at a time, so
// saved work keeps loading after a format change or a parameter rename. Each upgrade is a pure
// JSON -> JSON function; tests/pipeline/fixtures keeps one document of every old form.
#include <cmath>

#include "fathom/core/Error.h"
#include "fathom/document/TransferFunction.h"

namespace fathom {

using nlohmann::json;

namespace {

[[noreturn]] void fail(const std::string& path, const std::string& why) { throw ParameterError::at(path, why); }

// Version 0 (the pre-release format written before 2026-12):
//   {"version": 0, "pipeline": [{"name": "gaussian", "parameters": {"sd": 1.5}, "enabled": true}],
//    "coloring": {...}, "render": {...}}
// Steps were called "pipeline", each step held its parameters in a nested "parameters" object,
// and some operations and parameters had other names (renamedOperations0, renamedParameters0).
struct Rename {
  const char* op;
  const char* from;
  const char* to;
};
constexpr std::pair<const char*, const char*> renamedOperations0[] = {
    {"sharpen", "laplacian_sharpen"}, {"smooth", "gaussian"}, {"box", "mean"}, {"map", "intensity_map"}};
constexpr Rename renamedParameters0[] = {
    {"gaussian", "sd", "sigma"}, {"laplacian_sharpen", "c", "strength"}, {"mean", "n", "size"}, {"median", "n", "size"}};

json upgradeStep0(const json& step, const std::string& path) {
  if (!step.is_object()) fail(path, "a version-0 step must be an object");
  json upgraded = json::object();
  for (const auto& [key, value] : step.items()) {
    if (key == "name") {
      if (!value.is_string()) fail(path + "/name", "must be an operation name");
      std::string name = value.get<std::string>();
      for (const auto& [from, to] : renamedOperations0)
        if (name == from) name = to;
      upgraded["op"] = name;
    } else if (key == "enabled") {
      upgraded["enabled"] = value;
    } else if (key == "parameters") {
      if (!value.is_object()) fail(path + "/parameters", "must be an object");
    } else {
      fail(path + "/" + key, "unknown key in a version-0 step (expected name, parameters, enabled)");
    }
  }
  if (!upgraded.contains("op")) fail(path, "missing \"name\" (the operation name)");
  const std::string op = upgraded["op"];
  if (auto parameters = step.find("parameters"); parameters != step.end()) {
    for (const auto& [key, value] : parameters->items()) {
      std::string name = key;
      json converted = value;
      for (const auto& rename : renamedParameters0)
        if (op == rename.op && name == rename.from) name = rename.to;
      // Version 0's median took a radius; version 1 takes the odd edge length 2r+1.
      if (op == "median" && key == "radius") {
        if (!value.is_number()) fail(path + "/parameters/radius", "must be a number");
        name = "size";
        converted = 2 * value.get<int64_t>() + 1;
      }
      if (name == "op" || name == "enabled") fail(path + "/parameters/" + key, "reserved name");
      upgraded[name] = converted;
    }
  }
  return upgraded;
}

json upgrade0to1(const json& document) {
  json upgraded{{"fathom", 1}};
  for (const auto& [key, value] : document.items()) {
    if (key == "version") continue;
    if (key == "pipeline") {
      if (!value.is_array()) fail("/pipeline", "must be a list of steps");
      json steps = json::array();
      for (size_t index = 0; index < value.size(); ++index)
        steps.push_back(upgradeStep0(value[index], "/pipeline/" + std::to_string(index)));
      upgraded["steps"] = steps;
    } else if (key == "coloring" || key == "render" || key == "description") {
      upgraded[key] = value;
    } else {
      fail("/" + key, "unknown key in a version-0 document (expected version, pipeline, coloring, render)");
    }
  }
  return upgraded;
}

int versionOf(const json& document) {
  if (auto version = document.find("fathom"); version != document.end()) {
    if (!version->is_number_integer()) fail("/fathom", "must be the document version (an integer)");
    return version->get<int>();
  }
  if (auto version = document.find("version"); version != document.end()) {
    if (!version->is_number_integer() || version->get<int>() != 0)
      fail("/version", "unknown document version (current documents say \"fathom\": " +
                           std::to_string(TransferFunction::currentVersion) + ")");
    return 0;
  }
  if (document.contains("pipeline")) return 0;
  fail("/fathom", "missing: a transfer-function document starts with {\"fathom\": " +
                      std::to_string(TransferFunction::currentVersion) + ", \"steps\": [...]}");
}

}  // namespace

json migrateTransferFunction(json document) {
  if (!document.is_object()) throw ParameterError("/: a transfer-function document must be a JSON object");
  int version = versionOf(document);
  if (version > TransferFunction::currentVersion)
    fail("/fathom", "version " + std::to_string(version) + " is newer than this fathom reads (up to " +
                        std::to_string(TransferFunction::currentVersion) + ")");
  if (version < 0) fail("/fathom", "version " + std::to_string(version) + " does not exist");
  if (version == 0) document = upgrade0to1(document);
  // Later: if (version <= 1) document = upgrade1to2(document); ...
  return document;
}

}  // namespace fathom
