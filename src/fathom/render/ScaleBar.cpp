#include "fathom/render/ScaleBar.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "fathom/image/BitmapFont.h"
#include "fathom/render/Camera.h"

namespace fathom {

double centerPixelSize(const RenderSettings& settings, const Grid& grid) {
  Vec3 extent{double(grid.dims.x) * grid.spacing.x, double(grid.dims.y) * grid.spacing.y,
              double(grid.dims.z) * grid.spacing.z};
  return Camera(settings.view, extent).pixelSize();
}

double scaleBarLength(double pixelSize, int imageWidth) {
  double target = 0.2 * imageWidth * pixelSize;
  if (!(target > 0) || !std::isfinite(target)) return 0;
  double power = std::pow(10.0, std::floor(std::log10(target)));
  double best = power;
  for (double step : {1.0, 2.0, 5.0})
    if (step * power <= target) best = step * power;
  return best;
}

void drawScaleBar(Image& image, double pixelSize, const std::string& unit, bool perspective) {
  double length = scaleBarLength(pixelSize, image.width);
  if (!(length > 0)) return;
  int pixels = std::max(1, int(std::lround(length / pixelSize)));
  int scale = image.width >= 800 ? 2 : 1;
  int thickness = 3 * scale, margin = 10 * scale;
  int right = image.width - margin, bottom = image.height - margin;
  int left = std::max(0, right - pixels);
  // A dark halo keeps the bar readable on a white background too.
  auto fill = [&](int x0, int y0, int x1, int y1, uint32_t rgba) {
    for (int y = std::max(0, y0); y < std::min(image.height, y1); ++y)
      for (int x = std::max(0, x0); x < std::min(image.width, x1); ++x) {
        uint8_t* pixel = image.pixel(x, y);
        pixel[0] = uint8_t(rgba >> 24), pixel[1] = uint8_t(rgba >> 16), pixel[2] = uint8_t(rgba >> 8), pixel[3] = 255;
      }
  };
  fill(left - 1, bottom - thickness - 1, right + 1, bottom + 1, 0x000000ff);
  fill(left, bottom - thickness, right, bottom, 0xffffffff);
  // The font has no µ: µm is written um.
  std::string shown = unit;
  if (shown.starts_with("\xc2\xb5")) shown = "u" + shown.substr(2);
  char label[64];
  std::snprintf(label, sizeof label, "%g%s%s%s", length, shown.empty() ? "" : " ", shown.c_str(), perspective ? " AT CENTER" : "");
  int width = textWidth(label, scale);
  drawText(image, right - width, bottom - thickness - 3 * scale - kGlyphHeight * scale, label, 0xffffffff, scale);
}

}  // namespace fathom
