#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <limits>
#include <random>
#include <vector>

#include "fathom/core/Error.h"
#include "fathom/ops/IntensityTable.h"

namespace fathom {

TEST(IntensityTable, InterpolatesLinearlyAndClampsOutside) {
  IntensityTable table({{10, 0}, {20, 100}, {30, 50}});
  EXPECT_DOUBLE_EQ(table.apply(-5.0), 0);
  EXPECT_DOUBLE_EQ(table.apply(10.0), 0);
  EXPECT_DOUBLE_EQ(table.apply(15.0), 50);
  EXPECT_DOUBLE_EQ(table.apply(20.0), 100);
  EXPECT_DOUBLE_EQ(table.apply(27.5), 62.5);
  EXPECT_DOUBLE_EQ(table.apply(1e9), 50);
}

TEST(IntensityTable, RepeatedBreakpointIsAJumpWhereTheLastPointWins) {
  IntensityTable table({{0, 0}, {5, 1}, {5, 9}, {10, 10}});
  EXPECT_DOUBLE_EQ(table.apply(4.0), 0.8);
  EXPECT_DOUBLE_EQ(table.apply(5.0), 9);
  EXPECT_DOUBLE_EQ(table.apply(7.5), 9.5);
}

TEST(IntensityTable, DefaultIsIdentityAndComposeWithIdentityIsNeutral) {
  IntensityTable identity;
  EXPECT_TRUE(identity.isIdentity());
  EXPECT_EQ(identity.apply(3.25f), 3.25f);
  IntensityTable table({{0, 1}, {1, 3}});
  EXPECT_EQ(IntensityTable::compose(identity, table).points(), table.points());
  EXPECT_EQ(IntensityTable::compose(table, identity).points(), table.points());
}

TEST(IntensityTable, RejectsDecreasingOrEmptyPoints) {
  EXPECT_THROW(IntensityTable({{1, 0}, {0, 1}}), ParameterError);
  EXPECT_THROW(IntensityTable(std::vector<IntensityTable::Point>{}), ParameterError);
  EXPECT_THROW(IntensityTable({{0, NAN}}), ParameterError);
}

// compose(a, b) must equal applying a then b, including where a is decreasing, where b has a jump,
// and outside both tables' ranges.
TEST(IntensityTable, ComposeEqualsSequentialApplication) {
  IntensityTable a({{-10, 40}, {0, 0}, {5, 20}, {5, 25}, {20, 30}, {30, -5}});
  IntensityTable b({{-2, 7}, {3, -1}, {10, 10}, {18, 18}, {18, 2}, {26, 12}});
  IntensityTable both = IntensityTable::compose(a, b);
  std::mt19937 generator(7);
  std::uniform_real_distribution<double> distribution(-20, 40);
  for (int sample = 0; sample < 20000; ++sample) {
    double value = distribution(generator);
    EXPECT_NEAR(both.apply(value), b.apply(a.apply(value)), 1e-9) << "at " << value;
  }
  for (double value : {-100.0, -10.0, 0.0, 5.0, 20.0, 30.0, 100.0})
    EXPECT_NEAR(both.apply(value), b.apply(a.apply(value)), 1e-9) << "at " << value;
}

// Tables with thousands of breakpoints (equalize) use the cell index; it must agree with a plain
// search everywhere, including exactly at breakpoints.
TEST(IntensityTable, LargeTablesAgreeWithLinearSearch) {
  std::vector<IntensityTable::Point> points;
  std::mt19937 generator(3);
  std::uniform_real_distribution<double> step(0.0, 2.0), level(-5, 5);
  double in = -1000;
  for (int index = 0; index < 3000; ++index) points.push_back({in += (index % 7 == 0 ? 0.0 : step(generator)), level(generator)});
  IntensityTable table(points);
  auto reference = [&](double value) {
    if (value < points.front()[0]) return points.front()[1];
    if (value >= points.back()[0]) return points.back()[1];
    size_t segment = 0;
    while (points[segment + 1][0] <= value) ++segment;
    double width = points[segment + 1][0] - points[segment][0];
    return points[segment][1] + (value - points[segment][0]) * (points[segment + 1][1] - points[segment][1]) / width;
  };
  std::uniform_real_distribution<double> anywhere(-1100, in + 100);
  for (int sample = 0; sample < 20000; ++sample) {
    double value = anywhere(generator);
    EXPECT_NEAR(table.apply(value), reference(value), 1e-9);
  }
  for (size_t index = 0; index + 1 < points.size(); ++index) {
    if (points[index + 1][0] == points[index][0]) continue;
    EXPECT_NEAR(table.apply(points[index][0]), points[index][1], 1e-12) << index;
  }
}

// Equalize's tables are uniform: their rows take a vectorized path that computes the position
// inside a segment instead of the distance from its breakpoint, so a value may round to the float
// next to the per-value apply()'s, never further: at breakpoints, between them, outside, for NaN.
// Equally spaced breakpoints (equalize's table) interpolate in float between float outputs,
// 16 voxels at a time where the CPU allows: a row must give the bits of the one-value float
// apply(), and stay within a few float steps of the double apply() (float rounding of the two
// breakpoint outputs, their difference and one fused multiply-add).
TEST(IntensityTable, UniformTableRowsMatchTheFloatApplyAndStayNearTheDoubleOne) {
  std::vector<IntensityTable::Point> points;
  std::mt19937 generator(5);
  std::uniform_real_distribution<double> level(-3, 7);
  const double first = -12.5, step = 0.37;
  for (int index = 0; index <= 4096; ++index) points.push_back({first + step * index, level(generator)});
  IntensityTable table(points);
  std::vector<float> input;
  std::uniform_real_distribution<float> anywhere(float(first - 50), float(first + step * 4096 + 50));
  for (int sample = 0; sample < 50000; ++sample) input.push_back(anywhere(generator));
  for (const auto& point : points) input.push_back(float(point[0]));
  for (const auto& point : points) input.push_back(std::nextafter(float(point[0]), -1e30f));
  input.push_back(std::numeric_limits<float>::quiet_NaN());
  input.push_back(std::numeric_limits<float>::infinity());
  input.push_back(-std::numeric_limits<float>::infinity());
  std::vector<float> output(input.size());
  table.apply(input, output);
  // The float position resolves the input to float steps of the table's largest breakpoint
  // (|in| up to 1503: steps of 2^-13): the level may be that of an input 3 such steps away, plus
  // 4 float steps of the output (levels in [-3, 7]: 4 * 2^-21).
  const double inputSteps = 3 * std::ldexp(1.0, -13), outputSteps = 4 * std::ldexp(1.0, -21);
  // Interpolation never leaves the range of the breakpoints' levels, but for the rounding of
  // one multiply-add (no overshoot where rounding puts a position past the last breakpoint).
  double lowest = 1e30, highest = -1e30;
  for (const auto& point : points) {
    lowest = std::min(lowest, double(float(point[1])));
    highest = std::max(highest, double(float(point[1])));
  }
  int64_t differentBits = 0, far = 0, outsideRange = 0;
  double worst = 0;
  for (size_t index = 0; index + 3 < input.size(); ++index) {
    differentBits += output[index] != table.apply(input[index]);
    const double value = input[index], exact = table.apply(value);
    const double reach = std::max(std::fabs(table.apply(value - inputSteps) - exact),
                                  std::fabs(table.apply(value + inputSteps) - exact));
    const double error = std::fabs(double(output[index]) - exact);
    worst = std::max(worst, error - reach);
    far += error > reach + outputSteps;
    outsideRange += output[index] < lowest - outputSteps || output[index] > highest + outputSteps;
  }
  EXPECT_EQ(differentBits, 0);
  EXPECT_EQ(far, 0) << "worst excess over the input's reach " << worst;
  EXPECT_EQ(outsideRange, 0);
  // In place (input and output the same span) gives the same.
  std::vector<float> inPlace = input;
  table.apply(inPlace, inPlace);
  EXPECT_EQ(std::memcmp(inPlace.data(), output.data(), output.size() * sizeof(float)), 0);
  EXPECT_TRUE(std::isnan(output[input.size() - 3]));
  EXPECT_EQ(output[input.size() - 2], float(points.back()[1]));
  EXPECT_EQ(output[input.size() - 1], float(points.front()[1]));
}

}  // namespace fathom
