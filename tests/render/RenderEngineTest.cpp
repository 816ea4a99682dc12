// The renderer through the evaluation engine: every evaluation mode gives the same picture, and
// integrated evaluation computes only what the rays reach.
#include <gtest/gtest.h>

#include <cmath>

#include "RenderTestSupport.h"
#include "fathom/core/Error.h"
#include "fathom/pipeline/EvaluationMode.h"
#include "ImageCompare.h"
#include "fathom/scene/RenderScene.h"

namespace fathom {
namespace {

std::shared_ptr<const Volume> blobs(bool wall = false) {
  return std::make_shared<const Volume>(test::makeVolume({80, 72, 64}, [wall](int64_t x, int64_t y, int64_t z) {
    if (wall && y < 12) return 1000.0;  // an opaque wall facing the camera of the front view
    double a = std::exp(-((x - 30.0) * (x - 30.0) + (y - 36.0) * (y - 36.0) + (z - 30.0) * (z - 30.0)) / 150.0);
    double b = std::exp(-((x - 55.0) * (x - 55.0) + (y - 30.0) * (y - 30.0) + (z - 40.0) * (z - 40.0)) / 60.0);
    return 1000 * (a + 0.7 * b) + double((x * 7 + y * 13 + z * 5) % 17);  // a little structured noise
  }));
}

TransferFunction chain() {
  TransferFunction tf;
  tf.steps.push_back(parseStepArgument("median:size=3"));
  tf.steps.push_back(parseStepArgument("gaussian:sigma=1"));
  return tf;
}

Image renderWith(EvaluationMode mode, const std::string& renderMode, RenderStats* stats = nullptr,
                 SessionStats* engineStats = nullptr, bool wall = false) {
  SessionOptions options;
  options.mode = mode;
  RenderScene scene = makeRenderScene(blobs(wall), chain(), options);
  if (wall) {
    scene.settings.view.azimuth = scene.settings.view.elevation = 0;
    scene.settings.view.perspective = false;
  }
  scene.settings.mode = renderMode;
  scene.settings.isoValues = {400};
  scene.settings.view.width = scene.settings.view.height = 96;
  VolumeRenderer renderer(scene.channels);
  Image image = renderer.render(scene.settings, stats);
  if (engineStats) *engineStats = scene.session->stats(0);
  return image;
}

TEST(RenderEngine, EvaluationModesGiveTheSameImage) {
  for (const char* renderMode : {"dvr", "mip", "iso"}) {
    Image reconstructed = renderWith(EvaluationMode::Reconstruct, renderMode);
    for (EvaluationMode mode : {EvaluationMode::Integrated, EvaluationMode::Hybrid}) {
      ImageDifference difference = compareImages(reconstructed, renderWith(mode, renderMode));
      EXPECT_LE(difference.maxChannelDifference, 1) << renderMode << " " << toString(mode);
    }
  }
}

TEST(RenderEngine, IntegratedEvaluationComputesOnlyWhatRaysReach) {
  RenderStats stats;
  SessionStats engine;
  // Every ray meets the opaque wall (the default ramp gives the top of the range full opacity)
  // and stops there, so the volume behind it is never computed.
  renderWith(EvaluationMode::Integrated, "dvr", &stats, &engine, true);
  ASSERT_FALSE(engine.steps.empty());
  uint64_t computed = engine.steps.back().voxelsComputed;
  EXPECT_GT(computed, 0u);
  EXPECT_LT(double(computed), 0.5 * double(80 * 72 * 64)) << "integrated evaluation computed the whole volume";
  EXPECT_LT(stats.touchedFraction(), 0.5);
  // Reconstruction computes everything, and the picture is the same.
  SessionStats reconstructed;
  Image full = renderWith(EvaluationMode::Reconstruct, "dvr", nullptr, &reconstructed, true);
  EXPECT_EQ(reconstructed.steps.back().voxelsComputed, uint64_t(80 * 72 * 64));
  EXPECT_LE(compareImages(full, renderWith(EvaluationMode::Integrated, "dvr", nullptr, nullptr, true)).maxChannelDifference, 1);
}

// A small object in a large empty (constant) volume: rays cross empty space everywhere, and the
// engine's bounds prove it transparent without computing it (Field::bound), so integrated
// evaluation computes little more than the bricks around the object; the image is the same.
TEST(RenderEngine, EmptySpaceIsProvenEmptyWithoutComputingIt) {
  auto volume = std::make_shared<const Volume>(test::makeVolume({96, 96, 96}, [](int64_t x, int64_t y, int64_t z) {
    double r = std::sqrt((x - 47.5) * (x - 47.5) + (y - 47.5) * (y - 47.5) + (z - 47.5) * (z - 47.5));
    return r < 10 ? 1000.0 : 0.0;
  }));
  auto render = [&](EvaluationMode mode, SessionStats& engine) {
    SessionOptions options;
    options.mode = mode;
    options.brickSize = 16;
    TransferFunction document = chain();
    document.coloring = {{"opacity_points", {{0, 0}, {100, 0}, {1000, 0.5}}}};
    RenderScene scene = makeRenderScene(volume, document, options);
    scene.settings.view.width = scene.settings.view.height = 64;
    VolumeRenderer renderer(scene.channels);
    Image image = renderer.render(scene.settings);
    engine = scene.session->stats(0);
    return image;
  };
  SessionStats integrated, reconstructed;
  Image lazy = render(EvaluationMode::Integrated, integrated);
  Image full = render(EvaluationMode::Reconstruct, reconstructed);
  const double voxels = 96.0 * 96 * 96;
  EXPECT_EQ(double(reconstructed.steps.back().voxelsComputed), voxels);
  // The sphere's bricks and their neighbors: 64 of the 216 bricks at most.
  EXPECT_LT(double(integrated.steps.back().voxelsComputed), 0.3 * voxels);
  EXPECT_LE(compareImages(full, lazy).maxChannelDifference, 1);
}

}  // namespace
}  // namespace fathom

namespace fathom {
namespace {

// After an edit the renderer starts over on the new field but keeps its buffers: the picture is
// the one a new renderer makes, with nothing of the old field left in it (its skipping knowledge,
// tiles, gradients or color range).
TEST(RenderEngine, ReplacingTheFieldGivesTheNewFieldsPicture) {
  for (const char* renderMode : {"dvr", "mip", "iso"}) {
    SessionOptions options;
    options.mode = EvaluationMode::Integrated;
    RenderScene scene = makeRenderScene(blobs(), chain(), options);
    scene.settings.mode = renderMode;
    scene.settings.isoValues = {400};
    scene.settings.view.width = scene.settings.view.height = 96;
    VolumeRenderer renderer(scene.channels);
    Image before = renderer.render(scene.settings);
    scene.session->setStepParameter(1, "sigma", 3.0);
    renderer.replaceField(0, scene.session->field(0));
    Image after = renderer.render(scene.settings);
    std::vector<RenderChannel> fresh = scene.channels;
    fresh[0].field = scene.session->field(0);
    VolumeRenderer reference(fresh);
    EXPECT_EQ(compareImages(after, reference.render(scene.settings)).maxChannelDifference, 0) << renderMode;
    EXPECT_GT(compareImages(before, after).maxChannelDifference, 8) << renderMode << ": the edit changed nothing";
  }
  // Another grid is refused.
  SessionOptions options;
  RenderScene scene = makeRenderScene(blobs(), chain(), options);
  VolumeRenderer renderer(scene.channels);
  Grid other;
  other.dims = {8, 8, 8};
  EXPECT_THROW(renderer.replaceField(0, std::make_shared<DenseField>(other, std::make_shared<std::vector<float>>(512, 0.f))),
               ParameterError);
}

// Through a session and a chain, the preview level's picture is the full one at a coarser
// resolution (RenderAnalytic.PreviewLevelKeepsBeerLambertAndTheCrop checks its opacities).
TEST(RenderEngine, ThePreviewLevelShowsThePictureThatFollows) {
  SessionOptions options;
  options.mode = EvaluationMode::Integrated;
  options.previewVoxels = 48 * 48 * 48;  // 80x72x64 previews at 2
  RenderScene scene = makeRenderScene(blobs(), chain(), options);
  ASSERT_EQ(scene.session->previewFactor(), 2);
  scene.settings.view.width = scene.settings.view.height = 96;
  for (const char* renderMode : {"dvr", "mip"}) {
    scene.settings.mode = renderMode;
    VolumeRenderer full(scene.channels);
    VolumeRenderer preview(scene.previewChannels(), scene.session->previewFactor());
    const Image image = full.render(scene.settings);
    const ImageDifference close = compareImages(image, preview.render(scene.settings));
    EXPECT_GT(close.ssim, 0.95) << renderMode;
    EXPECT_LT(close.meanAbsoluteDifference, 1.0) << renderMode;
  }
}

}  // namespace
}  // namespace fathom
