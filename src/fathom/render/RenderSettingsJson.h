#pragma once
// JSON form of the coloring and render sections of a transfer-function document. Readers reject
// unknown keys and bad values with ParameterError naming the JSON path (e.g. "/coloring/shininess").
#include <nlohmann/json_fwd.hpp>

#include <string>

#include "fathom/render/RenderSettings.h"

namespace fathom {

ColoringSettings readColoringSettings(const nlohmann::json& json, const std::string& jsonPath);
RenderSettings readRenderSettings(const nlohmann::json& json, const std::string& jsonPath);
nlohmann::json toJson(const ColoringSettings& coloring);
nlohmann::json toJson(const RenderSettings& settings);

}  // namespace fathom
