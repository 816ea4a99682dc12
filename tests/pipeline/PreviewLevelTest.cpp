// The preview level: a downsampled volume, the chain with its voxel lengths scaled, and a session
// that keeps both in step with the edits.
#include <gtest/gtest.h>

#include <cmath>

#include "TestData.h"
#include "fathom/core/Error.h"
#include "fathom/pipeline/CoarserLevel.h"
#include "fathom/pipeline/Session.h"
#include "fathom/volume/Downsample.h"

namespace fathom {
namespace {

// The mean of v(x) = x over the block of `factor` voxels starting at `start`, cut at `size`.
double blockMean(int64_t start, int64_t factor, int64_t size) {
  double sum = 0;
  int64_t count = 0;
  for (int64_t x = start; x < std::min(start + factor, size); ++x) sum += double(x), ++count;
  return sum / double(count);
}

TEST(Downsample, EachVoxelIsItsBlocksMeanAndTheFrameStays) {
  const Index3 dims{5, 4, 3};
  Volume volume = test::makeVolume(dims, [](int64_t x, int64_t y, int64_t z) { return x + 10.0 * y + 100.0 * z; },
                                   {0.5, 1, 2});
  volume.grid().origin = {10, 20, 30};
  Volume coarse = downsample(volume, 2);
  ASSERT_EQ(coarse.dims(), (Index3{3, 2, 2}));
  EXPECT_EQ(coarse.grid().spacing, (Vec3{1, 2, 4}));
  // Voxel 0 sits at the center of fine voxels 0 and 1 on each axis.
  EXPECT_EQ(coarse.grid().origin, (Vec3{10.25, 20.5, 31}));
  for (int64_t z = 0; z < 2; ++z)
    for (int64_t y = 0; y < 2; ++y)
      for (int64_t x = 0; x < 3; ++x) {
        // The mean of a sum over a box is the sum of the per-axis means.
        const double expected = blockMean(2 * x, 2, 5) + 10 * blockMean(2 * y, 2, 4) + 100 * blockMean(2 * z, 2, 3);
        EXPECT_NEAR(coarse.at(x, y, z), expected, 1e-4) << x << " " << y << " " << z;
      }
  EXPECT_FLOAT_EQ(coarse.at(2, 1, 1), 4 + 25 + 200);  // the far corner averages one x and one z layer
  EXPECT_THROW(downsample(volume, 0), ParameterError);
  EXPECT_EQ(downsample(volume, 1).channel(0)[7], volume.channel(0)[7]);
}

TEST(Downsample, TheOriginShiftFollowsTheOrientation) {
  Volume volume = test::makeVolume({4, 4, 4}, [](int64_t, int64_t, int64_t) { return 1.0; }, {1, 3, 1});
  // Index x runs along physical y and index y along physical -x.
  volume.grid().direction = {0, -1, 0, 1, 0, 0, 0, 0, 1};
  Volume coarse = downsample(volume, 2);
  EXPECT_DOUBLE_EQ(coarse.grid().origin.x, -1.5);  // half a fine voxel along index y (spacing 3)
  EXPECT_DOUBLE_EQ(coarse.grid().origin.y, 0.5);   // half a fine voxel along index x (spacing 1)
  EXPECT_DOUBLE_EQ(coarse.grid().origin.z, 0.5);
  EXPECT_FLOAT_EQ(coarse.at(1, 1, 1), 1.0f);
}

double number(const TransferStep& step, const std::string& name) { return std::get<double>(step.params.at(name)); }

TEST(CoarserLevel, DividesVoxelLengthsAndNothingElse) {
  EXPECT_DOUBLE_EQ(number(atCoarserLevel(parseStepArgument("gaussian:sigma=1.5"), 2), "sigma"), 0.75);
  // Spacing units need no change: the coarser grid's spacing is already larger.
  EXPECT_DOUBLE_EQ(number(atCoarserLevel(parseStepArgument("gaussian:sigma=1.5,physical=true"), 2), "sigma"), 1.5);
  // No sigma means sigma 1; the axes stay absent so the step remains valid.
  TransferStep defaults = atCoarserLevel(parseStepArgument("gaussian"), 2);
  EXPECT_DOUBLE_EQ(number(defaults, "sigma"), 0.5);
  EXPECT_EQ(defaults.params.count("sigma_x"), 0u);
  TransferStep axes = atCoarserLevel(parseStepArgument("gaussian:sigma_x=2,sigma_y=4,sigma_z=6"), 2);
  EXPECT_DOUBLE_EQ(number(axes, "sigma_x"), 1);
  EXPECT_DOUBLE_EQ(number(axes, "sigma_y"), 2);
  EXPECT_DOUBLE_EQ(number(axes, "sigma_z"), 3);
  EXPECT_EQ(axes.params.count("sigma"), 0u);
  // Odd sizes go to the nearest odd value, inside the parameter's range.
  EXPECT_DOUBLE_EQ(number(atCoarserLevel(parseStepArgument("mean:size=5"), 2), "size"), 3);
  EXPECT_DOUBLE_EQ(number(atCoarserLevel(parseStepArgument("mean:size=3"), 2), "size"), 1);
  EXPECT_DOUBLE_EQ(number(atCoarserLevel(parseStepArgument("dilate:size=9"), 2), "size"), 5);
  EXPECT_DOUBLE_EQ(number(atCoarserLevel(parseStepArgument("mean:size=9"), 4), "size"), 3);
  EXPECT_DOUBLE_EQ(number(atCoarserLevel(parseStepArgument("median:size=3"), 2), "size"), 3);  // 3 is median's least
  EXPECT_DOUBLE_EQ(number(atCoarserLevel(parseStepArgument("median:size=7"), 2), "size"), 3);
  EXPECT_DOUBLE_EQ(number(atCoarserLevel(parseStepArgument("median"), 2), "size"), 3);
  // Strengths, iterations and intensities are not lengths.
  for (const char* text : {"laplacian_sharpen:strength=0.7", "diffusion:iterations=4,conductance=30",
                           "intensity_map:points=[[0,0],[100,1]]", "unsharp:k=3"}) {
    TransferStep step = parseStepArgument(text);
    TransferStep coarse = atCoarserLevel(step, 2);
    for (const auto& [name, value] : step.params) EXPECT_EQ(coarse.params.at(name), value) << text << " " << name;
  }
  EXPECT_THROW(atCoarserLevel(parseStepArgument("mean"), 0), ParameterError);
}

TEST(CoarserLevel, ScalesEveryChannelsOwnStepsAndStaysValid) {
  Chain tf;
  tf.steps = {parseStepArgument("median:size=5"), parseStepArgument("gaussian:sigma=3")};
  tf.channels.push_back({1, {parseStepArgument("mean:size=7")}});
  Chain coarse = atCoarserLevel(tf, 2);
  EXPECT_DOUBLE_EQ(number(coarse.steps[1], "sigma"), 1.5);
  EXPECT_DOUBLE_EQ(number(coarse.channels[0].steps.at(0), "size"), 3);  // 3.5 to the nearest odd
  for (size_t index = 0; index < coarse.steps.size(); ++index)
    EXPECT_NO_THROW(validateStep(coarse.steps[index], "/steps/" + std::to_string(index)));
}

// A linear ramp is its own block mean (at the block's center) and its own Gaussian away from the
// borders, so the preview of gaussian -> intensity_map is known exactly in the interior.
TEST(SessionPreview, IsTheChainOnTheCoarserLevelAndFollowsEdits) {
  auto ramp = [](double x, double y, double z) { return x + 2 * y + 3 * z; };
  auto volume = std::make_shared<const Volume>(
      test::makeVolume({64, 64, 64}, [&](int64_t x, int64_t y, int64_t z) { return ramp(double(x), double(y), double(z)); }));
  Chain tf;
  tf.steps = {parseStepArgument("gaussian:sigma=2"), parseStepArgument("intensity_map:points=[[0,0],[400,800]]")};
  for (EvaluationMode mode : {EvaluationMode::Reconstruct, EvaluationMode::Integrated}) {
    SessionOptions options;
    options.mode = mode;
    options.previewVoxels = 32 * 32 * 32;
    Session session(volume, tf, options);
    ASSERT_EQ(session.previewFactor(), 2);
    auto check = [&](double scale) {
      auto field = session.previewField(0);
      const Grid& grid = field->grid();
      ASSERT_EQ(grid.dims, (Index3{32, 32, 32}));
      EXPECT_EQ(grid.spacing, (Vec3{2, 2, 2}));
      field->ensure(grid.bounds());
      auto values = field->values();
      int64_t wrong = 0;
      // sigma 2 becomes 1 voxel of the level, truncated at 4: 4 voxels from the border are exact.
      for (int64_t z = 4; z < 28; ++z)
        for (int64_t y = 4; y < 28; ++y)
          for (int64_t x = 4; x < 28; ++x) {
            const double expected = scale * ramp(2 * x + 0.5, 2 * y + 0.5, 2 * z + 0.5);
            wrong += std::fabs(values[size_t(grid.index(x, y, z))] - expected) > 1e-3 * 400;
          }
      EXPECT_EQ(wrong, 0) << toString(mode) << " scale " << scale;
    };
    check(2);
    session.setStepParameter(1, "points", ControlPoints{{0, 0}, {400, 400}});
    check(1);
  }
}

TEST(SessionPreview, SmallVolumesAndZeroVoxelsHaveNoLevel) {
  auto volume = std::make_shared<const Volume>(test::makeVolume({16, 16, 16}, [](int64_t x, int64_t, int64_t) { return x; }));
  Session small(volume, {}, {});
  EXPECT_EQ(small.previewFactor(), 1);
  EXPECT_EQ(small.previewField(0), small.field(0));
  SessionOptions off;
  off.previewVoxels = 0;
  Session none(volume, {}, off);
  EXPECT_EQ(none.previewFactor(), 1);
  SessionOptions tiny;
  tiny.previewVoxels = 16;  // 4096 voxels: 2 leaves 512, 4 leaves 64, 8 leaves 8
  EXPECT_EQ(Session(volume, {}, tiny).previewFactor(), 8);
}

}  // namespace
}  // namespace fathom
