#pragma once
// Where a volume's content is: the box of the voxels brighter than a channel's opacity start,
// which is what the default picture shows. The default view zooms to it, so a cell in a wide
// empty field is not a speck in the middle of the image.
#include <optional>
#include <span>

#include "fathom/volume/Box.h"

namespace fathom {

// The box of the voxels of `values` (x fastest, `dims`) above `threshold`, trimmed of the
// outermost half percent of them on each side of each axis: the background's noise puts a few
// voxels above any threshold anywhere, and one hot pixel must not make the box the whole volume.
// Empty when fewer than 64 voxels are above.
std::optional<Box> contentBox(std::span<const float> values, Index3 dims, double threshold);

}  // namespace fathom
