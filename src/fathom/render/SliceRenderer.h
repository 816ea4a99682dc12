#pragma once
// Orthogonal slices of a (processed) field through the coloring's colormap, at the physical
// aspect ratio: one image pixel per smallest in-plane spacing, values interpolated linearly along
// the coarser axis. Orientation: axis z shows x to the right and y downwards (as Fiji and napari
// do); axes x and y show z upwards, matching the renderer's front view.
#include <array>
#include <cstdint>
#include <vector>  // before Field.h, which uses std::vector without including it

#include "fathom/pipeline/Field.h"
#include "fathom/image/Image.h"
#include "fathom/render/RenderSettings.h"

namespace fathom {

// `axis` 0, 1, 2 = x, y, z; `index` the slice along it; `range` the intensities at the colormap's
// ends (the coloring's own range wins). Calls field.ensure for the slice only. Throws
// ParameterError on an index outside the volume.
Image renderSlice(Field& field, const ColoringSettings& coloring, std::array<double, 2> range, int axis,
                  int64_t index);

}  // namespace fathom
