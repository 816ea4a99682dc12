#pragma once
// A scale bar for rendered stills: a bar of a round physical length (1, 2 or 5 times a power of
// ten) about a fifth of the image wide, labelled with its length and unit, at the bottom right.
// Exact for orthographic views; for perspective ones it holds on the plane through the volume's
// center (the label says so with "at center").
#include <string>

#include "fathom/image/Image.h"
#include "fathom/render/RenderSettings.h"
#include "fathom/volume/Grid.h"

namespace fathom {

// Physical size of one image pixel on the plane through the volume's center, for `settings`'
// view of a volume on `grid`.
double centerPixelSize(const RenderSettings& settings, const Grid& grid);

// The round length the bar shows for that pixel size and image width.
double scaleBarLength(double pixelSize, int imageWidth);

void drawScaleBar(Image& image, double pixelSize, const std::string& unit, bool perspective);

}  // namespace fathom
