#include "fathom/render/RenderSettingsJson.h"

#include <nlohmann/json.hpp>

#include <cmath>
#include <cstdio>
#include <initializer_list>
#include <set>

#include "fathom/core/Error.h"
#include "fathom/render/ColorName.h"
#include "fathom/render/Colormap.h"

namespace fathom {
namespace {

using json = nlohmann::json;

std::string formatNumber(double value) {
  char text[32];
  std::snprintf(text, sizeof text, "%g", value);
  return text;
}

[[noreturn]] void fail(const std::string& path, const std::string& message) {
  throw ParameterError(path + ": " + message);
}

void requireObject(const json& value, const std::string& path) {
  if (!value.is_object()) fail(path, "must be an object");
}

void rejectUnknownKeys(const json& object, std::initializer_list<const char*> known, const std::string& path) {
  std::set<std::string> names(known.begin(), known.end());
  for (const auto& [key, value] : object.items())
    if (!names.count(key)) {
      std::string list;
      for (const char* name : known) list += (list.empty() ? "" : ", ") + std::string(name);
      fail(path + "/" + key, "unknown key (known: " + list + ")");
    }
}

double number(const json& value, const std::string& path) {
  if (!value.is_number()) fail(path, "must be a number");
  double result = value.get<double>();
  if (!std::isfinite(result)) fail(path, "must be finite");
  return result;
}

bool boolean(const json& value, const std::string& path) {
  if (!value.is_boolean()) fail(path, "must be true or false");
  return value.get<bool>();
}

std::string text(const json& value, const std::string& path) {
  if (!value.is_string()) fail(path, "must be a string");
  return value.get<std::string>();
}

template <size_t N>
std::array<double, N> numbers(const json& value, const std::string& path) {
  if (!value.is_array() || value.size() != N) fail(path, "must be an array of " + std::to_string(N) + " numbers");
  std::array<double, N> result{};
  for (size_t index = 0; index < N; ++index) result[index] = number(value[index], path + "/" + std::to_string(index));
  return result;
}

double atLeast(double value, double minimum, const std::string& path, bool strict = false) {
  if (strict ? !(value > minimum) : !(value >= minimum))
    fail(path, std::string("must be ") + (strict ? "> " : ">= ") + formatNumber(minimum));
  return value;
}

double between(double value, double low, double high, const std::string& path) {
  if (!(value >= low && value <= high)) fail(path, "must be between " + formatNumber(low) + " and " + formatNumber(high));
  return value;
}

std::array<double, 4> color(const json& value, const std::string& path) {
  if (value.is_string()) return parseColor(value.get<std::string>(), path);
  if (value.is_array() && (value.size() == 3 || value.size() == 4)) {
    std::array<double, 4> rgba{0, 0, 0, 1};
    for (size_t index = 0; index < value.size(); ++index)
      rgba[index] = between(number(value[index], path + "/" + std::to_string(index)), 0, 1, path + "/" + std::to_string(index));
    return rgba;
  }
  fail(path, "must be a color: a name, \"#rrggbb\" or [r, g, b(, a)] in 0..1");
}

ColorLayer readLayer(const json& value, const std::string& path) {
  requireObject(value, path);
  rejectUnknownKeys(value, {"low", "center", "high", "color", "opacity", "surface"}, path);
  ColorLayer layer;
  for (const char* key : {"low", "center", "high"})
    if (!value.contains(key)) fail(path, std::string("missing \"") + key + "\"");
  layer.low = number(value["low"], path + "/low");
  layer.center = number(value["center"], path + "/center");
  layer.high = number(value["high"], path + "/high");
  if (!(layer.low <= layer.center && layer.center <= layer.high)) fail(path, "needs low <= center <= high");
  if (value.contains("color")) {
    auto rgba = color(value["color"], path + "/color");
    layer.color = {rgba[0], rgba[1], rgba[2]};
  }
  if (value.contains("opacity")) layer.opacity = between(number(value["opacity"], path + "/opacity"), 0, 1, path + "/opacity");
  if (value.contains("surface")) layer.surface = boolean(value["surface"], path + "/surface");
  return layer;
}

}  // namespace

ColoringSettings readColoringSettings(const json& value, const std::string& jsonPath) {
  requireObject(value, jsonPath);
  rejectUnknownKeys(value,
                    {"colormap", "range", "opacity_points", "opacity_scale", "layers", "shading", "ambient",
                     "diffuse", "specular", "shininess", "visible"},
                    jsonPath);
  ColoringSettings settings;
  auto path = [&](const char* key) { return jsonPath + "/" + key; };
  if (value.contains("colormap")) {
    settings.colormap = text(value["colormap"], path("colormap"));
    try {
      Colormap::named(settings.colormap);
    } catch (const ParameterError& error) {
      fail(path("colormap"), error.what());
    }
  }
  if (value.contains("range")) {
    auto range = numbers<2>(value["range"], path("range"));
    if (!(range[0] < range[1])) fail(path("range"), "needs low < high");
    settings.range = range;
  }
  if (value.contains("opacity_points")) {
    const json& points = value["opacity_points"];
    std::string base = path("opacity_points");
    if (!points.is_array() || points.empty()) fail(base, "must be a non-empty array of [intensity, opacity]");
    for (size_t index = 0; index < points.size(); ++index) {
      std::string at = base + "/" + std::to_string(index);
      auto point = numbers<2>(points[index], at);
      between(point[1], 0, 1, at + "/1");
      if (!settings.opacityPoints.empty() && point[0] < settings.opacityPoints.back()[0])
        fail(at, "intensities must not decrease");
      settings.opacityPoints.push_back(point);
    }
  }
  if (value.contains("opacity_scale"))
    settings.opacityScale = atLeast(number(value["opacity_scale"], path("opacity_scale")), 0, path("opacity_scale"));
  if (value.contains("layers")) {
    const json& layers = value["layers"];
    if (!layers.is_array()) fail(path("layers"), "must be an array");
    for (size_t index = 0; index < layers.size(); ++index)
      settings.layers.push_back(readLayer(layers[index], path("layers") + "/" + std::to_string(index)));
  }
  if (value.contains("shading")) settings.shading = boolean(value["shading"], path("shading"));
  if (value.contains("ambient")) settings.ambient = atLeast(number(value["ambient"], path("ambient")), 0, path("ambient"));
  if (value.contains("diffuse")) settings.diffuse = atLeast(number(value["diffuse"], path("diffuse")), 0, path("diffuse"));
  if (value.contains("specular"))
    settings.specular = atLeast(number(value["specular"], path("specular")), 0, path("specular"));
  if (value.contains("shininess"))
    settings.shininess = atLeast(number(value["shininess"], path("shininess")), 0, path("shininess"), true);
  if (value.contains("visible")) settings.visible = boolean(value["visible"], path("visible"));
  return settings;
}

RenderSettings readRenderSettings(const json& value, const std::string& jsonPath) {
  requireObject(value, jsonPath);
  rejectUnknownKeys(value,
                    {"mode", "view", "sample_distance", "background", "iso_values", "gradient_threshold", "jitter",
                     "crop", "clip_planes", "attenuation", "orientation"},
                    jsonPath);
  RenderSettings settings;
  auto path = [&](const char* key) { return jsonPath + "/" + key; };
  if (value.contains("mode")) {
    settings.mode = text(value["mode"], path("mode"));
    static const std::set<std::string> modes{"dvr", "mip", "minip", "average", "attenuated_mip", "iso", "boundary"};
    if (!modes.count(settings.mode))
      fail(path("mode"), "unknown mode '" + settings.mode + "' (dvr, mip, minip, average, attenuated_mip, iso, boundary)");
  }
  if (value.contains("view")) {
    const json& view = value["view"];
    std::string base = path("view");
    requireObject(view, base);
    rejectUnknownKeys(view, {"azimuth", "elevation", "zoom", "pan", "perspective", "field_of_view", "width", "height"},
                      base);
    ViewSettings& out = settings.view;
    if (view.contains("azimuth")) out.azimuth = number(view["azimuth"], base + "/azimuth");
    if (view.contains("elevation")) out.elevation = between(number(view["elevation"], base + "/elevation"), -90, 90, base + "/elevation");
    if (view.contains("zoom")) out.zoom = atLeast(number(view["zoom"], base + "/zoom"), 0, base + "/zoom", true);
    if (view.contains("pan")) out.pan = numbers<2>(view["pan"], base + "/pan");
    if (view.contains("perspective")) out.perspective = boolean(view["perspective"], base + "/perspective");
    if (view.contains("field_of_view")) {
      out.fieldOfView = number(view["field_of_view"], base + "/field_of_view");
      if (!(out.fieldOfView > 0 && out.fieldOfView < 180)) fail(base + "/field_of_view", "must be between 0 and 180 degrees");
    }
    for (const char* key : {"width", "height"})
      if (view.contains(key)) {
        const json& size = view[key];
        if (!size.is_number_integer() || size.get<int64_t>() < 1 || size.get<int64_t>() > 16384)
          fail(base + "/" + key, "must be an integer from 1 to 16384");
        (std::string(key) == "width" ? out.width : out.height) = size.get<int>();
      }
  }
  if (value.contains("sample_distance"))
    settings.sampleDistance = atLeast(number(value["sample_distance"], path("sample_distance")), 0, path("sample_distance"), true);
  if (value.contains("background")) settings.background = color(value["background"], path("background"));
  if (value.contains("iso_values")) {
    const json& values = value["iso_values"];
    if (!values.is_array()) fail(path("iso_values"), "must be an array of numbers");
    for (size_t index = 0; index < values.size(); ++index)
      settings.isoValues.push_back(number(values[index], path("iso_values") + "/" + std::to_string(index)));
  }
  if (value.contains("gradient_threshold"))
    settings.gradientThreshold =
        atLeast(number(value["gradient_threshold"], path("gradient_threshold")), 0, path("gradient_threshold"));
  if (value.contains("jitter")) settings.jitter = boolean(value["jitter"], path("jitter"));
  if (value.contains("orientation")) settings.orientation = boolean(value["orientation"], path("orientation"));
  if (value.contains("crop")) {
    auto crop = numbers<6>(value["crop"], path("crop"));
    for (int axis = 0; axis < 3; ++axis)
      if (!(crop[size_t(2 * axis)] < crop[size_t(2 * axis + 1)])) fail(path("crop"), "needs x0 < x1, y0 < y1, z0 < z1");
    settings.crop = crop;
  }
  if (value.contains("clip_planes")) {
    const json& planes = value["clip_planes"];
    if (!planes.is_array()) fail(path("clip_planes"), "must be an array of [a, b, c, d]");
    for (size_t index = 0; index < planes.size(); ++index) {
      std::string at = path("clip_planes") + "/" + std::to_string(index);
      auto plane = numbers<4>(planes[index], at);
      if (plane[0] == 0 && plane[1] == 0 && plane[2] == 0) fail(at, "needs a non-zero normal (a, b, c)");
      settings.clipPlanes.push_back(plane);
    }
  }
  if (value.contains("attenuation"))
    settings.attenuation = atLeast(number(value["attenuation"], path("attenuation")), 0, path("attenuation"));
  return settings;
}

json toJson(const ColoringSettings& coloring) {
  json out;
  out["colormap"] = coloring.colormap;
  if (coloring.range) out["range"] = *coloring.range;
  if (!coloring.opacityPoints.empty()) out["opacity_points"] = coloring.opacityPoints;
  out["opacity_scale"] = coloring.opacityScale;
  if (!coloring.layers.empty()) {
    out["layers"] = json::array();
    for (const ColorLayer& layer : coloring.layers)
      out["layers"].push_back({{"low", layer.low}, {"center", layer.center}, {"high", layer.high},
                               {"color", layer.color}, {"opacity", layer.opacity}, {"surface", layer.surface}});
  }
  out["shading"] = coloring.shading;
  out["ambient"] = coloring.ambient;
  out["diffuse"] = coloring.diffuse;
  out["specular"] = coloring.specular;
  out["shininess"] = coloring.shininess;
  out["visible"] = coloring.visible;
  return out;
}

json toJson(const RenderSettings& settings) {
  json out;
  out["mode"] = settings.mode;
  const ViewSettings& view = settings.view;
  out["view"] = {{"azimuth", view.azimuth}, {"elevation", view.elevation}, {"zoom", view.zoom}, {"pan", view.pan},
                 {"perspective", view.perspective}, {"field_of_view", view.fieldOfView}, {"width", view.width},
                 {"height", view.height}};
  out["sample_distance"] = settings.sampleDistance;
  out["background"] = settings.background;
  if (!settings.isoValues.empty()) out["iso_values"] = settings.isoValues;
  if (settings.gradientThreshold) out["gradient_threshold"] = *settings.gradientThreshold;
  out["jitter"] = settings.jitter;
  out["orientation"] = settings.orientation;
  if (settings.crop) out["crop"] = *settings.crop;
  if (!settings.clipPlanes.empty()) out["clip_planes"] = settings.clipPlanes;
  out["attenuation"] = settings.attenuation;
  return out;
}

}  // namespace fathom
