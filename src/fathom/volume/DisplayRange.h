#pragma once
// The display range a file was saved with (ImageJ's min/max, NIfTI's cal_min/cal_max): readers
// keep it in the volume's metadata under one key, so that whoever picks a colormap range finds
// it without knowing the format.
#include <array>
#include <optional>
#include <string>

#include "fathom/volume/Volume.h"

namespace fathom {

inline constexpr const char* kDisplayRangeKey = "display_range";

// "LOW HIGH" with enough digits to read back the same doubles.
std::string formatDisplayRange(std::array<double, 2> range);
// The volume's display range, when its metadata holds a valid one (finite, low < high).
std::optional<std::array<double, 2>> displayRangeOf(const Volume& volume);

}  // namespace fathom
