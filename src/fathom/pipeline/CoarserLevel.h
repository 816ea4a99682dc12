#pragma once
// The same chain for a level of the volume `factor` times coarser (downsample()):
// every parameter its operation marks as a length in voxels (ParamSpec::voxelLength) is divided
// by the factor, rounded to an allowed value, so a preview of the chain smooths over the same
// physical distances as the chain itself. Everything else (strengths, iterations, intensities)
// stays as it is.
#include "fathom/pipeline/Chain.h"

namespace fathom {

// One step at the coarser level. An odd size becomes the nearest odd value to size / factor, and
// every value is kept inside its parameter's range (median's smallest cube, 3, stays 3). Where
// all of a step's optional alternatives are absent (gaussian without any sigma), the first one's
// default is what applies, so it is the one scaled.
TransferStep atCoarserLevel(const TransferStep& step, int factor);
Chain atCoarserLevel(const Chain& chain, int factor);

}  // namespace fathom
