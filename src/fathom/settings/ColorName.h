#pragma once
// Colors as users write them: "black", "white", "transparent", "#rrggbb", "#rrggbbaa", or
// "r,g,b[,a]" with components in [0, 1]. Throws ParameterError naming `what`.
#include <array>
#include <string>
#include <string_view>

namespace fathom {

std::array<double, 4> parseColor(std::string_view text, std::string_view what);

}  // namespace fathom
