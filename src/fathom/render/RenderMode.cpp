#include "fathom/render/RenderMode.h"

#include "fathom/core/Error.h"

namespace fathom {
namespace {

constexpr RenderModeInfo kModes[] = {
    {RenderMode::Dvr, "dvr", "front-to-back compositing of shaded samples; a ray stops at opacity 0.99"},
    {RenderMode::Mip, "mip", "the colormap at the largest value along the ray"},
    {RenderMode::Minip, "minip", "the colormap at the smallest value along the ray"},
    {RenderMode::Average, "average", "the colormap at the mean of the samples"},
    {RenderMode::AttenuatedMip, "attenuated_mip",
     "as napari: the maximum of u·exp(−a·Σu·Δs/Δ0), u the value normalized to the range, a = `attenuation`"},
    {RenderMode::Iso, "iso",
     "the first crossing of any of `iso_values`, refined (regula falsi, 8 steps), shaded, colored by the colormap at that value"},
    {RenderMode::Boundary, "boundary",
     "the paper's dynamic boundary detection: opacity from the gradient magnitude (full where the value changes by the "
     "whole range over four voxels), color from the colormap; with `gradient_threshold` only samples whose gradient "
     "magnitude (intensity per physical unit) exceeds it"},
};

}  // namespace

std::span<const RenderModeInfo> renderModes() { return kModes; }

std::vector<std::string> renderModeNames() {
  std::vector<std::string> names;
  for (const RenderModeInfo& info : kModes) names.emplace_back(info.name);
  return names;
}

RenderMode renderModeFromName(std::string_view name) {
  for (const RenderModeInfo& info : kModes)
    if (info.name == name) return info.mode;
  std::string names;
  for (const RenderModeInfo& info : kModes) names += (names.empty() ? "" : ", ") + std::string(info.name);
  throw ParameterError("unknown render mode '" + std::string(name) + "' (" + names + ")");
}

}  // namespace fathom
