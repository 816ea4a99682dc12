#include "fathom/analysis/PeakFinding.h"

#include <algorithm>

namespace fathom {

std::vector<Peak> findPeaks(std::span<const double> signal, double minimumProminence) {
  const int size = int(signal.size());
  if (size == 0) return {};
  // The signal with one sample of floor on each side, so the ends behave like any other sample.
  double floor = std::min(0.0, *std::min_element(signal.begin(), signal.end()));
  std::vector<double> padded(size_t(size) + 2, floor);
  std::copy(signal.begin(), signal.end(), padded.begin() + 1);
  const int paddedSize = size + 2;

  std::vector<Peak> peaks;
  for (int index = 1; index < paddedSize - 1;) {
    if (!(padded[size_t(index - 1)] < padded[size_t(index)])) {
      ++index;
      continue;
    }
    int plateauEnd = index;  // last sample of a flat top
    while (plateauEnd + 1 < paddedSize - 1 && padded[size_t(plateauEnd + 1)] == padded[size_t(index)]) ++plateauEnd;
    if (padded[size_t(plateauEnd + 1)] < padded[size_t(index)]) {
      Peak peak;
      peak.index = (index + plateauEnd) / 2;  // padded coordinates until the end
      peak.height = padded[size_t(peak.index)];
      peaks.push_back(peak);
    }
    index = plateauEnd + 1;
  }

  for (Peak& peak : peaks) {
    const double height = peak.height;
    // Walk outwards until higher ground (or the end); the lowest point on the way is the base.
    int left = peak.index, leftMinimum = peak.index;
    while (left > 0 && padded[size_t(left - 1)] <= height) {
      --left;
      if (padded[size_t(left)] < padded[size_t(leftMinimum)]) leftMinimum = left;
    }
    int right = peak.index, rightMinimum = peak.index;
    while (right < paddedSize - 1 && padded[size_t(right + 1)] <= height) {
      ++right;
      if (padded[size_t(right)] < padded[size_t(rightMinimum)]) rightMinimum = right;
    }
    double base = std::max(padded[size_t(leftMinimum)], padded[size_t(rightMinimum)]);
    peak.prominence = height - base;
    const double level = height - 0.5 * peak.prominence;
    int walk = peak.index;
    while (walk > leftMinimum && padded[size_t(walk)] > level) --walk;
    double leftPosition = walk;
    if (padded[size_t(walk)] < level)
      leftPosition += (level - padded[size_t(walk)]) / (padded[size_t(walk + 1)] - padded[size_t(walk)]);
    walk = peak.index;
    while (walk < rightMinimum && padded[size_t(walk)] > level) ++walk;
    double rightPosition = walk;
    if (padded[size_t(walk)] < level)
      rightPosition -= (level - padded[size_t(walk)]) / (padded[size_t(walk - 1)] - padded[size_t(walk)]);
    // Back to the caller's coordinates, clamped to the samples that exist.
    peak.index -= 1;
    peak.leftBase = leftMinimum - 1;
    peak.rightBase = rightMinimum - 1;
    peak.leftPosition = std::clamp(leftPosition - 1, 0.0, double(size - 1));
    peak.rightPosition = std::clamp(rightPosition - 1, 0.0, double(size - 1));
  }

  std::stable_sort(peaks.begin(), peaks.end(),
                   [](const Peak& a, const Peak& b) { return a.prominence > b.prominence; });
  if (!peaks.empty() && minimumProminence > 0) {
    double cutoff = minimumProminence * peaks.front().prominence;
    std::erase_if(peaks, [&](const Peak& peak) { return peak.prominence < cutoff; });
  }
  return peaks;
}

}  // namespace fathom
