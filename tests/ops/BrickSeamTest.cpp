// The brick-seam property of Operation::compute: any box computed from its grown input (copied
// into its own buffer, so nothing beyond the contract is readable) equals the same voxels computed
// whole, bit for bit. Odd sizes and bricks that do not divide them exercise every border case.
#include <gtest/gtest.h>

#include "OpsTestSupport.h"

namespace fathom {
using namespace fathom::test;

struct SeamCase {
  std::string name;
  ParamMap params;
};

class BrickSeam : public ::testing::TestWithParam<SeamCase> {};

TEST_P(BrickSeam, BricksEqualTheWholeBitForBit) {
  Volume volume = makeNoiseVolume({37, 29, 23}, 1234);
  auto whole = makeOp(GetParam().name, GetParam().params, volume);
  auto expected = computeWhole(*whole, volume);
  for (Index3 brick : {Index3{8, 8, 8}, Index3{16, 5, 7}, Index3{37, 29, 1}, Index3{3, 29, 23}}) {
    auto op = makeOp(GetParam().name, GetParam().params, volume);
    auto bricked = computeBricked(*op, volume, brick);
    size_t mismatches = 0;
    for (size_t index = 0; index < expected.size(); ++index) mismatches += expected[index] != bricked[index];
    EXPECT_EQ(mismatches, 0u) << "brick " << brick.x << "x" << brick.y << "x" << brick.z;
  }
}

INSTANTIATE_TEST_SUITE_P(
    AllOperations, BrickSeam,
    ::testing::Values(SeamCase{"intensity_map", {{"points", ControlPoints{{0.2, 0.9}, {0.5, 0.1}, {0.8, 0.7}}}}},
                      SeamCase{"window", {{"low", 0.2}, {"high", 0.6}}},
                      SeamCase{"threshold", {{"low", 0.3}, {"high", 0.6}}},
                      SeamCase{"equalize", {{"bins", 64.0}}},
                      SeamCase{"depth_normalize", {{"smoothing", 3.0}}},
                      SeamCase{"gaussian", {{"sigma", 1.5}}},
                      SeamCase{"gaussian", {{"sigma_x", 0.6}, {"sigma_y", 2.2}, {"sigma_z", 1.0}}},
                      SeamCase{"mean", {{"size", 3.0}}},
                      SeamCase{"mean", {{"size", 5.0}}},
                      SeamCase{"median", {{"size", 3.0}}},
                      SeamCase{"median", {{"size", 5.0}}},
                      SeamCase{"median", {{"size", 7.0}}},
                      SeamCase{"laplacian_sharpen", {{"strength", 0.7}}},
                      SeamCase{"unsharp", {{"k", 2.5}, {"size", 5.0}}},
                      SeamCase{"gradient_magnitude", {}},
                      SeamCase{"diffusion", {{"iterations", 3.0}, {"conductance", 0.2}}},
                      SeamCase{"diffusion", {{"iterations", 2.0}, {"conductance", 0.1}, {"function", std::string("quadratic")}}},
                      SeamCase{"dilate", {{"size", 3.0}}},
                      SeamCase{"erode", {{"size", 5.0}}}),
    [](const ::testing::TestParamInfo<SeamCase>& info) { return info.param.name + "_" + std::to_string(info.index); });

}  // namespace fathom
