#pragma once
// A coarser level of a volume, for previews: the first picture after an edit comes from the chain
// run on it (Session::previewField), as a multi-resolution viewer shows its coarsest level first.
#include "fathom/volume/Volume.h"

namespace fathom {

// Each voxel of the result is the mean of a factor^3 block of `volume` (blocks at the far edges,
// where a dimension is not a multiple of `factor`, average the voxels they have). The grid keeps
// the physical frame: spacing times `factor`, each voxel at the center of its full block.
// Throws ParameterError for a factor below 1.
Volume downsample(const Volume& volume, int factor);

}  // namespace fathom
