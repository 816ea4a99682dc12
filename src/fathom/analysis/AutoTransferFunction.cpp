#include "fathom/analysis/AutoTransferFunction.h"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <array>
#include <string>

#include "fathom/core/Error.h"
#include "fathom/render/RenderSettingsJson.h"

namespace fathom {

namespace {

// The lowest iso-value is drawn skin-toned and the highest bone-white (CT: air/skin outside,
// bone the brightest); those in between get distinct hues.
constexpr std::array<double, 3> kLowestColor{0.93, 0.70, 0.55}, kHighestColor{1.00, 0.98, 0.90};
constexpr std::array<std::array<double, 3>, 4> kMiddleColors{
    {{0.35, 0.65, 1.00}, {0.55, 0.95, 0.45}, {1.00, 0.45, 0.40}, {0.85, 0.55, 1.00}}};

std::array<double, 3> layerColor(size_t index, size_t count) {
  if (index == 0) return kLowestColor;
  if (index + 1 == count) return kHighestColor;
  return kMiddleColors[(index - 1) % kMiddleColors.size()];
}

}  // namespace

AutoTransferFunction buildAutoTransferFunction(const ScaleIsovalues& scale, const std::vector<int>& ranks) {
  if (scale.peaks.empty())
    throw ParameterError("autotf: no boundary iso-values were found (try another --sigma or a lower gradient threshold)");
  AutoTransferFunction result;
  if (ranks.empty()) {
    for (const Isovalue& peak : scale.peaks)
      if (peak.prominence >= 0.1 * scale.peaks.front().prominence && result.isovalues.size() < 4)
        result.isovalues.push_back(peak);
  } else {
    for (int rank : ranks) {
      if (rank < 1 || rank > int(scale.peaks.size()))
        throw ParameterError("autotf: --peaks " + std::to_string(rank) + " does not exist (" +
                             std::to_string(scale.peaks.size()) + " peaks were found)");
      result.isovalues.push_back(scale.peaks[size_t(rank - 1)]);
    }
  }
  std::sort(result.isovalues.begin(), result.isovalues.end(),
            [](const Isovalue& a, const Isovalue& b) { return a.value < b.value; });
  const size_t count = result.isovalues.size();
  // Cut overlaps halfway between neighboring peaks, and keep each interval around its peak.
  std::vector<double> lows(count), highs(count);
  for (size_t index = 0; index < count; ++index) {
    lows[index] = std::min(result.isovalues[index].low, result.isovalues[index].value);
    highs[index] = std::max(result.isovalues[index].high, result.isovalues[index].value);
  }
  const double span = std::max(1e-9, *std::max_element(highs.begin(), highs.end()) - lows.front());
  const double epsilon = 1e-4 * span;  // the jump from 0 onto a band and back
  for (size_t index = 0; index + 1 < count; ++index)
    if (highs[index] + 2 * epsilon > lows[index + 1]) {
      double middle = 0.5 * (result.isovalues[index].value + result.isovalues[index + 1].value);
      highs[index] = std::min(highs[index], middle - 1.5 * epsilon);
      lows[index + 1] = std::max(lows[index + 1], middle + 1.5 * epsilon);
    }
  // Bands of equal width in [0, 1], with gaps of zero between them: band i is
  // [(2i+1)/(2n+1), (2i+2)/(2n+1)].
  const double unit = 1.0 / double(2 * count + 1);
  result.points.push_back({lows.front() - epsilon, 0.0});
  for (size_t index = 0; index < count; ++index) {
    double bandLow = unit * double(2 * index + 1), bandHigh = bandLow + unit, bandMiddle = 0.5 * (bandLow + bandHigh);
    double low = lows[index], high = highs[index], value = std::clamp(result.isovalues[index].value, low, high);
    if (index > 0 && low - epsilon > result.points.back()[0]) result.points.push_back({low - epsilon, 0.0});
    result.points.push_back({low, bandLow});
    if (value > low && value < high) result.points.push_back({value, bandMiddle});
    result.points.push_back({high, bandHigh});
    result.points.push_back({high + epsilon, 0.0});

    ColorLayer layer;
    layer.low = bandLow;
    layer.center = bandMiddle;
    layer.high = bandHigh;
    layer.color = layerColor(index, count);
    // Outer (lower-valued) surfaces stay translucent so the inner ones show through.
    layer.opacity = count == 1 ? 0.8 : 0.2 + 0.7 * double(index) / double(count - 1);
    result.coloring.layers.push_back(layer);
  }
  result.coloring.range = std::array<double, 2>{0.0, 1.0};
  result.coloring.shading = true;
  result.render.mode = "dvr";
  return result;
}

nlohmann::json toDocument(const AutoTransferFunction& transferFunction, const std::string& description) {
  nlohmann::json points = nlohmann::json::array();
  for (const auto& point : transferFunction.points) points.push_back({point[0], point[1]});
  return {{"fathom", 1},
          {"description", description},
          {"steps", nlohmann::json::array({{{"op", "intensity_map"}, {"points", points}}})},
          {"coloring", toJson(transferFunction.coloring)},
          {"render", toJson(transferFunction.render)}};
}

}  // namespace fathom
