#include "fathom/render/VolumeRenderer.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <mutex>
#include <string>

#include "fathom/core/Error.h"
#include "fathom/core/Parallel.h"
#include "fathom/render/BrickMap.h"
#include "fathom/render/FrameSetup.h"
#include "fathom/render/RayTracer.h"

namespace fathom {

struct VolumeRenderer::Channel {
  RenderChannel input;
  std::unique_ptr<BrickMap> map;
  std::optional<std::array<double, 2>> range;
  std::once_flag rangeOnce;
};

namespace {

double secondsSince(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

// The range of the field's finite values (0..1 when there are none), computing the field whole.
std::array<double, 2> finiteRange(Field& field) {
  field.ensure(field.grid().bounds());
  std::span<const float> values = field.values();
  using Range = std::array<float, 2>;
  constexpr float infinity = std::numeric_limits<float>::infinity();
  const Range range = parallelReduce(
      0, int64_t(values.size()), 1 << 16, Range{infinity, -infinity},
      [&](int64_t begin, int64_t end, Range part) {
        for (int64_t i = begin; i < end; ++i) {
          const float value = values[size_t(i)];
          if (std::isfinite(value)) part = {std::min(part[0], value), std::max(part[1], value)};
        }
        return part;
      },
      [](Range a, Range b) { return Range{std::min(a[0], b[0]), std::max(a[1], b[1])}; });
  if (!(range[0] <= range[1])) return {0, 1};
  return {double(range[0]), double(range[1])};
}

}  // namespace

VolumeRenderer::VolumeRenderer(std::vector<RenderChannel> channels, int levelFactor) : levelFactor_(levelFactor) {
  if (channels.empty()) throw ParameterError("nothing to render: no channels");
  if (levelFactor < 1) throw ParameterError("level factor must be at least 1 (got " + std::to_string(levelFactor) + ")");
  if (channels.size() > size_t(raycast::kMaxChannels))
    throw ParameterError("at most " + std::to_string(raycast::kMaxChannels) + " channels render together");
  for (const RenderChannel& input : channels)
    if (!input.field) throw ParameterError("render channel without a field");
  const Grid first = channels.front().field->grid();
  for (RenderChannel& input : channels) {
    if (!(input.field->grid().dims == first.dims) || !(input.field->grid().spacing == first.spacing))
      throw ParameterError("render channels must share one grid");
    auto channel = std::make_unique<Channel>();
    channel->map = std::make_unique<BrickMap>(*input.field);
    channel->input = std::move(input);
    channels_.push_back(std::move(channel));
  }
}

VolumeRenderer::~VolumeRenderer() = default;

void VolumeRenderer::replaceField(int index, std::shared_ptr<Field> field) {
  if (index < 0 || index >= channelCount()) throw ParameterError("render channel " + std::to_string(index) + " does not exist");
  if (!field) throw ParameterError("render channel without a field");
  Channel& old = *channels_[size_t(index)];
  old.map->reset(*field);  // checks the grid and brick size first
  auto channel = std::make_unique<Channel>();  // a fresh color range too
  channel->input = old.input;
  channel->input.field = std::move(field);
  channel->map = std::move(old.map);
  channels_[size_t(index)] = std::move(channel);
}

std::array<double, 2> VolumeRenderer::colorRange(int index) {
  Channel& channel = *channels_.at(size_t(index));
  std::call_once(channel.rangeOnce, [&] {
    const ColoringSettings& coloring = channel.input.coloring;
    if (coloring.range) {
      channel.range = *coloring.range;
    } else if (channel.input.fallbackRange) {
      channel.range = channel.input.fallbackRange;
    } else {
      channel.range = finiteRange(*channel.input.field);
    }
  });
  return *channel.range;
}

Image VolumeRenderer::renderSamples(const RenderSettings& settings, int samples, RenderStats* stats,
                                    const CancelToken& cancel) {
  if (samples <= 1 || !settings.jitter) return render(settings, stats, cancel);
  std::vector<float> sum;
  Image image;
  RenderStats total;
  for (int sample = 0; sample < samples; ++sample) {
    RenderStats frameStats;
    image = render(settings, &frameStats, cancel, uint32_t(sample));
    if (sum.empty()) sum.assign(image.rgba.size(), 0.f);
    for (size_t index = 0; index < sum.size(); ++index) sum[index] += image.rgba[index];
    total.accumulate(frameStats);
  }
  for (size_t index = 0; index < sum.size(); ++index) image.rgba[index] = uint8_t(std::lround(sum[index] / float(samples)));
  if (stats) *stats = total;
  return image;
}

Image VolumeRenderer::render(const RenderSettings& settings, RenderStats* stats, const CancelToken& cancel,
                             uint32_t jitterSeed) {
  cancel.check(raycast::kRenderCancelled);
  auto start = std::chrono::steady_clock::now();
  const Grid& grid = channels_.front()->input.field->grid();
  raycast::FrameSetup frame(settings, grid, levelFactor_);
  frame.jitterSeed = jitterSeed;
  for (size_t index = 0; index < channels_.size(); ++index) {
    Channel& channel = *channels_[index];
    if (channel.input.coloring.visible) frame.addChannel(*channel.map, channel.input.coloring, colorRange(int(index)));
  }
  frame.layOutBricks();
  double prepareSeconds = secondsSince(start);

  auto traceStart = std::chrono::steady_clock::now();
  Image image(frame.width, frame.height);
  const raycast::TraceCounters counters = raycast::traceFrame(frame, image, cancel);
  if (stats) {
    stats->prepareSeconds = prepareSeconds;
    stats->traceSeconds = secondsSince(traceStart);
    stats->rays = counters.rays;
    stats->samples = counters.samples;
    stats->skippedSamples = counters.skipped;
    stats->totalVoxels = grid.voxelCount();
    stats->touchedVoxels = 0;
    for (int c = 0; c < frame.channelCount; ++c)
      stats->touchedVoxels = std::max(stats->touchedVoxels, frame.maps[c]->touchedVoxels());
  }
  return image;
}

Image VolumeRenderer::renderPreview(const RenderSettings& settings, int factor, RenderStats* stats,
                                    const CancelToken& cancel) {
  if (factor <= 1) return render(settings, stats, cancel);
  RenderSettings coarse = settings;
  coarse.view.width = std::max(1, settings.view.width / factor);
  coarse.view.height = std::max(1, settings.view.height / factor);
  Image small = render(coarse, stats, cancel);
  // Bilinear enlargement to the requested size.
  Image image(settings.view.width, settings.view.height);
  double scaleX = double(small.width) / image.width, scaleY = double(small.height) / image.height;
  for (int y = 0; y < image.height; ++y) {
    double sy = std::clamp((y + 0.5) * scaleY - 0.5, 0.0, double(small.height - 1));
    int y0 = int(sy), y1 = std::min(y0 + 1, small.height - 1);
    double wy = sy - y0;
    for (int x = 0; x < image.width; ++x) {
      double sx = std::clamp((x + 0.5) * scaleX - 0.5, 0.0, double(small.width - 1));
      int x0 = int(sx), x1 = std::min(x0 + 1, small.width - 1);
      double wx = sx - x0;
      for (int c = 0; c < 4; ++c) {
        double top = small.pixel(x0, y0)[c] * (1 - wx) + small.pixel(x1, y0)[c] * wx;
        double bottom = small.pixel(x0, y1)[c] * (1 - wx) + small.pixel(x1, y1)[c] * wx;
        image.pixel(x, y)[c] = uint8_t(std::lround(top * (1 - wy) + bottom * wy));
      }
    }
  }
  return image;
}

Image renderField(std::shared_ptr<Field> field, const ColoringSettings& coloring, const RenderSettings& settings,
                  RenderStats* stats) {
  VolumeRenderer renderer({RenderChannel{std::move(field), coloring, std::nullopt}});
  return renderer.render(settings, stats);
}

}  // namespace fathom
