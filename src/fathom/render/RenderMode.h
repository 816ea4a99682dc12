#pragma once
// The render modes, listed once: the settings table's choices, the renderer's dispatch and the
// docs' table of modes all come from here.
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace fathom {

enum class RenderMode { Dvr, Mip, Minip, Average, AttenuatedMip, Iso, Boundary };

struct RenderModeInfo {
  RenderMode mode;
  std::string_view name;
  std::string_view help;  // what a pixel shows
};

std::span<const RenderModeInfo> renderModes();
std::vector<std::string> renderModeNames();
// Throws ParameterError listing the modes.
RenderMode renderModeFromName(std::string_view name);

}  // namespace fathom
