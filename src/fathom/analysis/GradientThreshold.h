#pragma once
// Choosing the gradient magnitude above which a voxel counts as boundary, from the data itself.
//
// The default looks only at ridge voxels (local maxima of the magnitude along the gradient): on
// a plateau those are noise wiggles, on a boundary they are the boundary's crest, and the two
// groups differ by the ratio of contrast to noise. Otsu's split of the log-magnitudes separates
// them whatever fraction of the volume the boundaries occupy (2% or 30%), where a fixed quantile
// would not, and the log makes the split depend on ratios, not on the intensity unit.
#include <cstdint>
#include <span>
#include <vector>

#include "fathom/analysis/Histogram.h"
#include "fathom/volume/Box.h"

namespace fathom {

// Otsu's threshold: the bin edge that maximizes the between-class variance of the counts.
// Returns the value of that edge (voxels >= it form the upper class); the histogram's low edge
// when there is no split (fewer than two non-empty bins).
double otsuThreshold(const Histogram& histogram);

// Otsu on log10 of the positive `magnitudes` where `mask` is set (empty mask: all). Values below
// 1e-3 of the largest are left out first: exactly flat regions (a windowed CT's air) would
// otherwise form a class of their own. Returns 0 when nothing is left.
double logOtsuThreshold(std::span<const float> magnitudes, std::span<const uint8_t> mask = {});

// The noise standard deviation of `values` (a whole grid), estimated robustly from the
// difference between each voxel and the mean of its six neighbors: on plateaus that difference
// is noise of variance 7/6·σ², near smooth boundaries it is small, so its median absolute value
// (times 1.4826, the MAD of a normal) ignores the boundaries. Exactly zero differences (flat,
// saturated regions such as a windowed CT's air) carry no noise information and are left out.
double estimateNoise(std::span<const float> values, Index3 dims);

// The standard deviation of each Sobel gradient component (gradient_magnitude's kernels) after a
// gaussian of `sigma` voxels, for white noise of standard deviation 1: the L2 norm of the
// separable derivative kernel. Multiplied by the noise, it scales the gradient magnitude of pure
// noise (a chi distribution with 3 degrees of freedom).
double gradientNoiseGain(double sigma);

// The q-quantile (q in [0, 1]) of the finite `values` where `mask` is set; ParameterError for a
// q outside [0, 1]; 0 for an empty selection.
double quantileOf(std::span<const float> values, double q, std::span<const uint8_t> mask = {});

}  // namespace fathom
