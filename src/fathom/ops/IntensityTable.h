#pragma once
// A piecewise-linear intensity -> intensity function: sorted breakpoints (in, out), linear in
// between, constant (clamped) outside the first and last breakpoint. Every pointwise operation
// exposes one, so the engine can fold consecutive tables into one with compose() and apply it in a
// single pass. Breakpoints may repeat an `in` value (a jump); at a repeated value the last point
// wins. Jumps at a float threshold are written as two adjacent floats (see Threshold), which is
// exact for float32 inputs because no float lies between them.
#include <array>
#include <cstdint>
#include <span>
#include <vector>

namespace fathom {

// A closed interval of values; unbounded() when nothing is known.
struct ValueBound {
  double low = 0, high = 0;
  static ValueBound unbounded();
  bool bounded() const;
};

class IntensityTable {
 public:
  using Point = std::array<double, 2>;  // {in, out}

  // The identity (no breakpoints).
  IntensityTable() = default;
  // Throws ParameterError when `points` is empty, non-finite or has decreasing 'in' values.
  explicit IntensityTable(std::vector<Point> points);

  bool isIdentity() const { return points_.empty(); }
  const std::vector<Point>& points() const { return points_; }

  double apply(double value) const;
  // The smallest interval holding apply(v) for every v in `input` (the table is piecewise linear:
  // its ends and the breakpoints inside decide).
  ValueBound bound(ValueBound input) const;
  // For float data. Equally spaced breakpoints (equalize) find the segment and interpolate in
  // float, exactly as apply() on a span does; the result then differs from the double apply() by
  // no more than moving the input 3 float steps of the largest breakpoint (|in|) would make,
  // plus a few float steps of the output.
  float apply(float value) const { return uniform_ ? uniformValue(value) : float(apply(double(value))); }
  // output[i] = apply(input[i]); input and output may be the same span.
  void apply(std::span<const float> input, std::span<float> output) const;
  // The same for one row, on the calling thread (for kernels that are already parallel).
  void applyRow(const float* input, float* output, int64_t count) const;

  // The table of `second` applied after `first` (second ∘ first), exact up to double rounding.
  static IntensityTable compose(const IntensityTable& first, const IntensityTable& second);

 private:
  size_t segmentOf(double value) const;  // index i with in[i] <= value < in[i+1], for value inside
  template <int capacity>
  void applySmall(const float* input, float* output, int64_t count) const;
  void applyLarge(const float* input, float* output, int64_t count) const;
  void applyUniform(const float* input, float* output, int64_t count) const;
  float uniformValue(float value) const;
  std::vector<Point> points_;
  std::vector<double> slopes_;  // slope of segment i (0 for a jump)
  // Uniform grid over [in.front, in.back] giving the first segment a cell can start in, so that
  // tables with thousands of breakpoints (equalize) still cost O(1) per value.
  std::vector<uint32_t> cellSegment_;
  double cellScale_ = 0;
  // More than 16 equally spaced breakpoints (equalize's bin centers): the segment and the position
  // in it are computed, without a scan.
  bool uniform_ = false;
  // The first and last breakpoint's input and 1 / spacing, as the float loop uses them.
  float uniformFirst_ = 0, uniformLast_ = 0, uniformScale_ = 0;
  // The breakpoints' outputs as floats: a segment's two ends are adjacent, so one 8-byte load
  // (one gather lane) fetches both.
  std::vector<float> uniformOutputs_;
};

}  // namespace fathom
