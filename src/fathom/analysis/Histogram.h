#pragma once
// A histogram of intensities over equal-width bins: the input of peak finding, boundary
// iso-values and plots. Counts are held as double so that smoothing and log scaling work on the
// same type; a plain histogram holds whole numbers.
#include <cstdint>
#include <optional>
#include <span>
#include <vector>

namespace fathom {

struct Histogram {
  double low = 0, high = 1;    // the bins cover [low, high]; a value equal to `high` goes in the last bin
  std::vector<double> counts;  // one per bin
  int64_t outside = 0;         // values outside [low, high] (only with an explicit range)

  int binCount() const { return int(counts.size()); }
  double binWidth() const { return counts.empty() ? 0 : (high - low) / double(counts.size()); }
  double binCenter(int bin) const { return low + (bin + 0.5) * binWidth(); }
  // The intensity at a fractional bin position (0 = low edge of bin 0, binCount() = high).
  double valueAt(double binPosition) const { return low + binPosition * binWidth(); }
  // The bin holding `value`, clamped into [0, binCount()).
  int binOf(double value) const;
  double total() const;
};

struct HistogramOptions {
  int bins = 256;
  // Range of the bins; default: the (masked) values' minimum and maximum.
  std::optional<double> low, high;
  // Whole-number data (8/16-bit files): widen the range to [min-0.5, max+0.5] and round the bin
  // width up to a whole number of intensity steps, so each bin holds the same number of possible
  // values (otherwise some bins get one value and others none: a comb that peak finding would
  // read as peaks). Only applies when the range is not given explicitly.
  bool integerValues = false;
};

// Counts the finite `values` (NaN/inf are skipped) where `mask` is non-zero (an empty mask keeps
// all; otherwise mask.size() must equal values.size()). Throws ParameterError for bins < 1, a
// mask of the wrong size or low >= high. An empty selection yields all-zero counts over [0, 1]
// (or the given range).
Histogram computeHistogram(std::span<const float> values, const HistogramOptions& options = {},
                           std::span<const uint8_t> mask = {});

// log10(1 + count) per bin: the scale on which small peaks next to a huge background stay visible.
Histogram logScaled(const Histogram& histogram);

// True when every finite value is a whole number (decides HistogramOptions::integerValues).
bool holdsWholeNumbers(std::span<const float> values);

}  // namespace fathom
