#pragma once
// The ray caster's modes (VolumeRenderer.h describes each) and their names in settings.
#include <string>

namespace fathom::raycast {

enum class Mode { Dvr, Mip, Minip, Average, AttenuatedMip, Iso, Boundary };

// Throws ParameterError for an unknown name.
Mode parseMode(const std::string& name);

}  // namespace fathom::raycast
