#include "fathom/io/VoxelEncoding.h"

#include <algorithm>
#include <memory>

#include "fathom/core/Memory.h"
#include "fathom/core/Parallel.h"
#include "fathom/io/Endian.h"

namespace fathom {
namespace {

// Pieces of 8 MiB: large enough that each write(2) and each parallel loop is worth its overhead,
// small enough to stay in the last-level cache between being filled and being written.
constexpr int64_t kPieceVoxels = int64_t(2) << 20;

std::span<const uint8_t> bytesOf(std::span<const float> values) {
  return {reinterpret_cast<const uint8_t*>(values.data()), values.size_bytes()};
}

// Hands `values` over as they are, piece by piece, counting what is done.
void consumeInPieces(std::span<const float> values, const BytesConsumer& consume, const ProgressReport& progress,
                     int64_t& done, int64_t total) {
  for (int64_t first = 0; first < int64_t(values.size()); first += kPieceVoxels) {
    const int64_t count = std::min<int64_t>(kPieceVoxels, int64_t(values.size()) - first);
    consume(bytesOf(values.subspan(size_t(first), size_t(count))));
    done += count;
    if (progress) progress(double(done) / double(total));
  }
}

}  // namespace

void forEachInterleavedFloatPiece(const Volume& volume, const BytesConsumer& consume, const ProgressReport& progress) {
  const int channels = volume.channelCount();
  const int64_t voxels = volume.voxelCount();
  int64_t done = 0;
  if (channels == 1 && !hostIsBigEndian()) {
    consumeInPieces(volume.channel(0), consume, progress, done, voxels);
    return;
  }
  const int64_t pieceVoxels = std::max<int64_t>(1, kPieceVoxels / channels);
  std::unique_ptr<float[]> storage = makeLargeBuffer(size_t(std::min(voxels, pieceVoxels) * channels));
  auto* buffer = reinterpret_cast<uint8_t*>(storage.get());
  for (int64_t first = 0; first < voxels; first += pieceVoxels) {
    const int64_t count = std::min(pieceVoxels, voxels - first);
    for (int channel = 0; channel < channels; ++channel) {
      auto source = volume.channel(channel);
      parallelFor(0, count, 1 << 15, [&](int64_t begin, int64_t end) {
        for (int64_t voxel = begin; voxel < end; ++voxel)
          storeValue<float>(buffer + (size_t(voxel) * size_t(channels) + size_t(channel)) * sizeof(float),
                            source[size_t(first + voxel)], hostIsBigEndian());
      });
    }
    consume({buffer, size_t(count * channels) * sizeof(float)});
    if (progress) progress(double(first + count) / double(voxels));
  }
}

void forEachPlanarFloatPiece(const Volume& volume, const BytesConsumer& consume, const ProgressReport& progress) {
  const int64_t voxels = volume.voxelCount();
  const int64_t total = voxels * volume.channelCount();
  int64_t done = 0;
  if (!hostIsBigEndian()) {
    for (int channel = 0; channel < volume.channelCount(); ++channel)
      consumeInPieces(volume.channel(channel), consume, progress, done, total);
    return;
  }
  std::unique_ptr<float[]> storage = makeLargeBuffer(size_t(std::min(voxels, kPieceVoxels)));
  auto* buffer = reinterpret_cast<uint8_t*>(storage.get());
  for (int channel = 0; channel < volume.channelCount(); ++channel) {
    auto source = volume.channel(channel);
    for (int64_t first = 0; first < voxels; first += kPieceVoxels) {
      const int64_t count = std::min(kPieceVoxels, voxels - first);
      parallelFor(0, count, 1 << 15, [&](int64_t begin, int64_t end) {
        for (int64_t voxel = begin; voxel < end; ++voxel)
          storeValue<float>(buffer + size_t(voxel) * sizeof(float), source[size_t(first + voxel)], true);
      });
      consume({buffer, size_t(count) * sizeof(float)});
      done += count;
      if (progress) progress(double(done) / double(total));
    }
  }
}

}  // namespace fathom
