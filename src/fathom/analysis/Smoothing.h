#pragma once
// Gaussian smoothing of a 1D signal (histogram counts), so that peak finding sees the shape of
// the distribution rather than bin-to-bin noise.
#include <span>
#include <vector>

#include "fathom/analysis/Histogram.h"

namespace fathom {

// Convolves with a Gaussian of standard deviation `sigmaBins` (in bins; 0 returns a copy),
// truncated at 4 sigma. Near the ends the kernel is renormalized over the bins that exist, so a
// constant signal stays constant and the total is kept up to the edges' share.
// Throws ParameterError for a negative or non-finite sigma.
std::vector<double> smoothGaussian(std::span<const double> signal, double sigmaBins);

// The same histogram with smoothed counts.
Histogram smoothed(const Histogram& histogram, double sigmaBins);

}  // namespace fathom
