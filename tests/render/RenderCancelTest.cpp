// Cancelling a frame: before it starts and from another thread while it runs, the render throws
// CancelledError soon, and the renderer then renders the same picture as one never cancelled.
#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <functional>
#include <thread>

#include "RenderTestSupport.h"
#include "fathom/core/CancelToken.h"
#include "fathom/render/VolumeRenderer.h"

namespace fathom {
namespace {

using Clock = std::chrono::steady_clock;

constexpr Index3 kDims{64, 64, 64};

// A dense field that counts ensure() calls; its first one (when armed) waits until `release`
// says so, which holds one tile of the frame while the test acts.
class WatchedField final : public Field {
 public:
  explicit WatchedField(std::shared_ptr<DenseField> inner) : inner_(std::move(inner)) {}
  const Grid& grid() const override { return inner_->grid(); }
  int brickSize() const override { return inner_->brickSize(); }
  void ensure(const Box& region) override { ensure(region, region); }
  void ensure(const Box&, const Box&) override {
    if (ensures_.fetch_add(1) == 0 && armed_) {
      entered_ = true;
      const auto deadline = Clock::now() + std::chrono::seconds(30);  // a broken test fails, never hangs
      while (!release_() && Clock::now() < deadline) std::this_thread::yield();
    }
  }
  bool isComputed(Index3) const override { return true; }
  std::span<const float> values() const override { return inner_->values(); }

  void holdFirstEnsureUntil(std::function<bool()> release) {
    release_ = std::move(release);
    armed_ = true;
  }
  int ensures() const { return ensures_.load(); }
  bool entered() const { return entered_.load(); }

 private:
  std::shared_ptr<DenseField> inner_;
  std::atomic<int> ensures_{0};
  std::atomic<bool> entered_{false};
  bool armed_ = false;
  std::function<bool()> release_;
};

std::shared_ptr<WatchedField> blobField() {
  Volume volume = test::makeVolume(kDims, [](int64_t x, int64_t y, int64_t z) {
    double r = std::hypot(x - 30.0, y - 34.0, z - 31.0);
    return 200 * std::exp(-r * r / 300.0) + double((x * 7 + y * 13 + z * 5) % 11);
  });
  return std::make_shared<WatchedField>(test::denseField(volume, 0, 16));
}

std::vector<RenderChannel> channelsOf(std::shared_ptr<Field> field) {
  RenderChannel channel{std::move(field), {}, std::nullopt};
  channel.coloring.range = std::array<double, 2>{0, 200};  // so no frame reads the field whole first
  channel.coloring.opacityPoints = {{20, 0}, {200, 0.2}};
  return {channel};
}

RenderSettings frameSettings() {
  RenderSettings settings;
  settings.mode = "dvr";
  settings.view.width = settings.view.height = 384;
  settings.sampleDistance = 0.25;
  return settings;
}

TEST(RenderCancel, ATokenCancelledBeforeTheFrameStopsItBeforeAnyWork) {
  auto field = blobField();
  VolumeRenderer renderer(channelsOf(field));
  CancelSource source;
  const CancelToken token = source.token();
  source.cancel();
  EXPECT_THROW(renderer.render(frameSettings(), nullptr, token), CancelledError);
  EXPECT_THROW(renderer.renderPreview(frameSettings(), 4, nullptr, token), CancelledError);
  EXPECT_EQ(field->ensures(), 0);
  // A token made after the cancellation is live.
  Image image = renderer.render(frameSettings(), nullptr, source.token());
  EXPECT_EQ(image.rgba, VolumeRenderer(channelsOf(blobField())).render(frameSettings()).rgba);
}

TEST(RenderCancel, ACancellationFromAnotherThreadStopsTheFrameSoonAndBreaksNothing) {
  const RenderSettings settings = frameSettings();
  auto uncancelledStart = Clock::now();
  const Image expected = VolumeRenderer(channelsOf(blobField())).render(settings);
  const double uncancelledSeconds = std::chrono::duration<double>(Clock::now() - uncancelledStart).count();

  auto field = blobField();
  VolumeRenderer renderer(channelsOf(field));
  CancelSource source;
  const CancelToken token = source.token();
  // The frame's first brick waits until the other thread has cancelled: the cancellation falls
  // inside the frame, whatever the scheduling.
  field->holdFirstEnsureUntil([&] { return token.cancelled(); });
  Clock::time_point cancelledAt;
  std::thread canceller([&] {
    while (!field->entered()) std::this_thread::yield();
    cancelledAt = Clock::now();
    source.cancel();
  });
  bool threw = false;
  try {
    renderer.render(settings, nullptr, token);
  } catch (const CancelledError&) {
    threw = true;
  }
  const auto stoppedAt = Clock::now();
  canceller.join();
  ASSERT_TRUE(threw);
  // Only the tiles already started finish: a small part of a frame of 576 tiles.
  const double afterCancel = std::chrono::duration<double>(stoppedAt - cancelledAt).count();
  EXPECT_LT(afterCancel, 0.5 * uncancelledSeconds) << "uncancelled frame: " << uncancelledSeconds << " s";

  // The same renderer, a live token: the picture of a renderer that was never cancelled.
  EXPECT_EQ(renderer.render(settings, nullptr, source.token()).rgba, expected.rgba);
  EXPECT_EQ(renderer.render(settings).rgba, expected.rgba);
}

}  // namespace
}  // namespace fathom
