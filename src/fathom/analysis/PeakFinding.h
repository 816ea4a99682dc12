#pragma once
// Local maxima of a 1D signal ranked by topographic prominence: how far a peak stands above the
// higher of the two lowest points that separate it from any higher ground (the definition of
// scipy.signal.peak_prominences). Prominence, not height, separates a real mode from a ripple on
// the flank of a bigger one.
#include <span>
#include <vector>

namespace fathom {

struct Peak {
  int index = 0;          // sample of the maximum (the middle of a flat top)
  double height = 0;      // signal value there
  double prominence = 0;  // height above the higher of the two bases
  int leftBase = 0, rightBase = 0;  // samples of the bases' minima (may be -1 / size: the ends)
  // Where the signal crosses height - prominence/2 on each side, in fractional samples (linear
  // interpolation; scipy.signal.peak_widths with rel_height=0.5).
  double leftPosition = 0, rightPosition = 0;
};

// All local maxima, most prominent first (ties: lower index first). Beyond both ends the signal
// is taken to be min(0, min(signal)), so a maximum at the first or last sample counts (a
// histogram's counts outside its range are zero). Peaks whose prominence is below
// `minimumProminence` times the largest prominence are dropped.
std::vector<Peak> findPeaks(std::span<const double> signal, double minimumProminence = 0);

}  // namespace fathom
