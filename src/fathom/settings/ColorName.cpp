#include "fathom/settings/ColorName.h"

#include <charconv>
#include <cstdlib>
#include <vector>

#include "fathom/core/Error.h"

namespace fathom {
namespace {

struct NamedColor {
  const char* name;
  std::array<double, 4> rgba;
};

constexpr NamedColor kNamed[] = {
    {"black", {0, 0, 0, 1}},   {"white", {1, 1, 1, 1}},   {"transparent", {0, 0, 0, 0}},
    {"grey", {0.5, 0.5, 0.5, 1}}, {"gray", {0.5, 0.5, 0.5, 1}}, {"red", {1, 0, 0, 1}},
    {"green", {0, 1, 0, 1}},   {"blue", {0, 0, 1, 1}},
};

}  // namespace

std::array<double, 4> parseColor(std::string_view text, std::string_view what) {
  auto fail = [&] {
    return ParameterError::at(std::string(what), "'" + std::string(text) +
                              "' is not a color (black, white, transparent, #rrggbb, #rrggbbaa, or r,g,b[,a] in 0..1)");
  };
  for (const NamedColor& named : kNamed)
    if (text == named.name) return named.rgba;
  if (!text.empty() && text[0] == '#') {
    std::string_view hex = text.substr(1);
    if (hex.size() != 6 && hex.size() != 8) throw fail();
    std::array<double, 4> rgba{0, 0, 0, 1};
    for (size_t component = 0; component < hex.size() / 2; ++component) {
      unsigned value = 0;
      auto [end, error] = std::from_chars(hex.data() + 2 * component, hex.data() + 2 * component + 2, value, 16);
      if (error != std::errc() || end != hex.data() + 2 * component + 2) throw fail();
      rgba[component] = value / 255.0;
    }
    return rgba;
  }
  std::vector<double> parts;
  size_t start = 0;
  while (start <= text.size()) {
    size_t comma = text.find(',', start);
    std::string part(text.substr(start, comma == std::string_view::npos ? std::string_view::npos : comma - start));
    char* end = nullptr;
    double value = std::strtod(part.c_str(), &end);
    if (part.empty() || *end != '\0' || !(value >= 0 && value <= 1)) throw fail();
    parts.push_back(value);
    if (comma == std::string_view::npos) break;
    start = comma + 1;
  }
  if (parts.size() != 3 && parts.size() != 4) throw fail();
  return {parts[0], parts[1], parts[2], parts.size() == 4 ? parts[3] : 1.0};
}

}  // namespace fathom
