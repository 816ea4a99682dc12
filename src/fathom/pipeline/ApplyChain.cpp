#include "fathom/pipeline/ApplyChain.h"

#include <algorithm>

#include "fathom/core/Error.h"
#include "fathom/pipeline/EvaluationMode.h"
#include "fathom/pipeline/Session.h"

namespace fathom {
namespace {

// Streaming slab by slab needs, per brick-cached step, the layer of bricks being computed and the
// layers just below and above it (halos); anything more only lets finished slabs linger.
uint64_t streamingBudget(Session& session, const std::vector<int>& channels) {
  size_t cachedSteps = 0;
  for (int channel : channels)
    for (const auto& step : session.evaluation(channel)->steps()) cachedSteps += step.evaluation == "cached";
  const Grid& grid = session.volume().grid();
  const uint64_t layerBytes =
      uint64_t(grid.dims.x) * uint64_t(grid.dims.y) * uint64_t(session.engine()->brickSize()) * sizeof(float);
  return std::min(defaultMemoryBudget(), std::max<uint64_t>(16ull << 20, cachedSteps * 3 * layerBytes));
}

void computeChannel(Session& session, int channel, std::span<float> target,
                    const std::function<void(int, double)>& progress) {
  auto report = [&](double fraction) {
    if (progress) progress(channel, fraction);
  };
  report(0);
  auto evaluation = session.evaluation(channel);
  const Grid& grid = session.volume().grid();
  if (evaluation->fullyMaterialized()) {
    auto values = evaluation->evaluateVolume();
    std::copy(values->begin(), values->end(), target.begin());
  } else {
    // Slabs of one brick layer, bottom to top: each needs only the layer below it in the caches.
    const int64_t slab = session.engine()->brickSize();
    const int64_t sliceVoxels = grid.dims.x * grid.dims.y;
    for (int64_t z = 0; z < grid.dims.z; z += slab) {
      Box box{{0, 0, z}, {grid.dims.x, grid.dims.y, std::min(grid.dims.z, z + slab)}};
      evaluation->evaluate(box, target.subspan(size_t(z * sliceVoxels), size_t(box.voxelCount())), box);
      evaluation->releaseBelow(box.upper.z);
      report(double(box.upper.z) / double(grid.dims.z));
    }
  }
  report(1);
}

}  // namespace

AppliedChain applyChain(std::shared_ptr<const Volume> volume, const Chain& chain, const ApplyOptions& options) {
  std::vector<int> channels = options.channels;
  for (int channel : channels)
    if (channel < 0 || channel >= volume->channelCount())
      throw ParameterError::at("channel", std::to_string(channel) + " does not exist (the volume has " +
                                              std::to_string(volume->channelCount()) + " channel(s))");
  if (channels.empty())
    for (int channel = 0; channel < volume->channelCount(); ++channel) channels.push_back(channel);

  SessionOptions sessionOptions;
  sessionOptions.mode = options.mode;
  sessionOptions.expectedFraction = 1.0;  // every voxel is read
  if (options.memoryBudget) sessionOptions.memoryBudget = *options.memoryBudget;
  Session session(volume, chain, sessionOptions);
  if (!options.memoryBudget && options.mode != EvaluationMode::Reconstruct)
    session.setMemoryBudget(streamingBudget(session, channels));

  AppliedChain result{Volume(volume->grid(), int(channels.size()), VoxelType::F32), {}};
  result.output.metadata = volume->metadata;
  for (size_t index = 0; index < channels.size(); ++index)
    computeChannel(session, channels[index], result.output.channel(int(index)), options.progress);
  for (int channel : channels) result.stats.push_back(session.stats(channel));
  return result;
}

}  // namespace fathom
