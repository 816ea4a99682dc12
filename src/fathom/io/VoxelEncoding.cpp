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

}  // namespace

void forEachInterleavedFloatPiece(const Volume& volume, const BytesConsumer& consume) {
  const int channels = volume.channelCount();
  const int64_t voxels = volume.voxelCount();
  if (channels == 1 && !hostIsBigEndian()) {
    consume(bytesOf(volume.channel(0)));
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
  }
}

void forEachPlanarFloatPiece(const Volume& volume, const BytesConsumer& consume) {
  const int64_t voxels = volume.voxelCount();
  if (!hostIsBigEndian()) {
    for (int channel = 0; channel < volume.channelCount(); ++channel) consume(bytesOf(volume.channel(channel)));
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
    }
  }
}

}  // namespace fathom
