#include "fathom/io/VoxelDecoding.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <vector>

#include "fathom/core/Error.h"
#include "fathom/core/Memory.h"
#include "fathom/core/Parallel.h"

namespace fathom {

Volume allocateVolume(const Grid& grid, int channels, VoxelType storedType, const std::string& file) {
  if (grid.dims.x <= 0 || grid.dims.y <= 0 || grid.dims.z <= 0)
    throw InputError(file + ": dimensions must be positive, got " + std::to_string(grid.dims.x) + " x " +
                     std::to_string(grid.dims.y) + " x " + std::to_string(grid.dims.z));
  if (channels <= 0) throw InputError(file + ": the number of channels must be positive");
  uint64_t bytes = checkedProduct({uint64_t(grid.dims.x), uint64_t(grid.dims.y), uint64_t(grid.dims.z),
                                   uint64_t(channels), sizeof(float)},
                                  file);
  checkAllocation(bytes, file);
  try {
    return Volume(grid, channels, storedType);
  } catch (const OutOfMemoryError& error) {
    throw OutOfMemoryError(file + ": " + error.what());
  } catch (const InputError& error) {
    throw InputError(file + ": " + error.what());
  } catch (const std::bad_alloc&) {
    throw OutOfMemoryError(file + ": not enough memory for the volume");
  }
}

uint64_t payloadBytes(Index3 dims, int channels, VoxelType type, const std::string& file) {
  if (dims.x <= 0 || dims.y <= 0 || dims.z <= 0 || channels <= 0)
    throw InputError(file + ": dimensions must be positive");
  return checkedProduct({uint64_t(dims.x), uint64_t(dims.y), uint64_t(dims.z), uint64_t(channels),
                         uint64_t(bytesPerVoxel(type))},
                        file);
}

void requirePayload(uint64_t available, uint64_t expected, const std::string& file) {
  if (available < expected)
    throw InputError(file + ": truncated: the header describes " + std::to_string(expected) +
                     " bytes of voxel data but only " + std::to_string(available) + " are present");
}

void decodeChannel(Volume& volume, int channel, std::span<const uint8_t> bytes, VoxelType type, bool bigEndian,
                   int64_t firstVoxel) {
  size_t voxelBytes = bytesPerVoxel(type);
  int64_t count = int64_t(bytes.size() / voxelBytes);
  auto target = volume.channel(channel);
  if (firstVoxel < 0 || firstVoxel + count > int64_t(target.size()))
    throw Error("decodeChannel: block exceeds the volume");
  parallelFor(0, count, 1 << 16, [&](int64_t begin, int64_t end) {
    convertToFloat(type, bytes.data() + size_t(begin) * voxelBytes, size_t(end - begin), bigEndian,
                   target.data() + firstVoxel + begin);
  });
}

void decodeInterleaved(Volume& volume, std::span<const uint8_t> bytes, VoxelType type, bool bigEndian,
                       int64_t firstVoxel) {
  int channels = volume.channelCount();
  if (channels == 1) return decodeChannel(volume, 0, bytes, type, bigEndian, firstVoxel);
  size_t voxelBytes = bytesPerVoxel(type);
  int64_t count = int64_t(bytes.size() / (voxelBytes * size_t(channels)));
  if (firstVoxel < 0 || firstVoxel + count > volume.voxelCount())
    throw Error("decodeInterleaved: block exceeds the volume");
  std::vector<float*> targets;
  for (int channel = 0; channel < channels; ++channel) targets.push_back(volume.channel(channel).data() + firstVoxel);
  parallelFor(0, count, 1 << 14, [&](int64_t begin, int64_t end) {
    std::vector<float> values(size_t(end - begin) * size_t(channels));
    convertToFloat(type, bytes.data() + size_t(begin) * voxelBytes * size_t(channels), values.size(), bigEndian,
                   values.data());
    for (int64_t voxel = begin; voxel < end; ++voxel)
      for (int channel = 0; channel < channels; ++channel)
        targets[size_t(channel)][voxel] = values[size_t(voxel - begin) * size_t(channels) + size_t(channel)];
  });
}

uint64_t rawPayloadOffset(uint64_t dataStart, uint64_t size, int64_t skip, uint64_t expected, const std::string& file) {
  const uint64_t available = size > dataStart ? size - dataStart : 0;
  if (skip == -1) {
    requirePayload(available, expected, file);
    return size - expected;
  }
  if (skip < 0 || uint64_t(skip) > available) requirePayload(0, expected, file);
  return dataStart + uint64_t(skip);
}

namespace {

// A file open for reading, closed on every path out.
class ReadDescriptor {
 public:
  explicit ReadDescriptor(const std::filesystem::path& path) : path_(path) {
    descriptor_ = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
    if (descriptor_ < 0) throw IoError(path.string() + ": cannot open for reading: " + std::strerror(errno));
  }
  ~ReadDescriptor() { ::close(descriptor_); }
  ReadDescriptor(const ReadDescriptor&) = delete;
  ReadDescriptor& operator=(const ReadDescriptor&) = delete;

  uint64_t size() const {
    struct stat status {};
    if (::fstat(descriptor_, &status) != 0) throw IoError(path_.string() + ": cannot read its size");
    return uint64_t(status.st_size);
  }
  // Exactly bytes.size() bytes from `offset`.
  void readAt(std::span<uint8_t> bytes, uint64_t offset) const {
    while (!bytes.empty()) {
      const ssize_t got = ::pread(descriptor_, bytes.data(), bytes.size(), off_t(offset));
      if (got < 0 && errno == EINTR) continue;
      if (got < 0) throw IoError(path_.string() + ": read failed: " + std::strerror(errno));
      if (got == 0) throw InputError(path_.string() + ": truncated while it was read");
      bytes = bytes.subspan(size_t(got));
      offset += uint64_t(got);
    }
  }

 private:
  std::filesystem::path path_;
  int descriptor_ = -1;
};

// Calls decode(bytes, firstVoxelOfPiece) for pieces of whole voxels of `voxelBytes`, read in
// parallel, each task into one buffer of its own.
template <class Decode>
void forEachPieceOfFile(const RawPayload& payload, size_t voxelBytes, int64_t voxels, Decode&& decode) {
  ReadDescriptor file(payload.path);
  const uint64_t bytes = uint64_t(voxels) * voxelBytes;
  const uint64_t size = file.size();
  requirePayload(size >= payload.offset ? size - payload.offset : 0, bytes, payload.path.string());
  const int64_t pieceVoxels = std::max<int64_t>(1, int64_t((size_t(1) << 20) / voxelBytes));
  const int64_t pieces = (voxels + pieceVoxels - 1) / pieceVoxels;
  parallelFor(0, pieces, 1, [&](int64_t begin, int64_t end) {
    std::vector<uint8_t> buffer;
    for (int64_t piece = begin; piece < end; ++piece) {
      const int64_t first = piece * pieceVoxels;
      const int64_t count = std::min(pieceVoxels, voxels - first);
      buffer.resize(size_t(count) * voxelBytes);
      file.readAt(buffer, payload.offset + uint64_t(first) * voxelBytes);
      decode(std::span<const uint8_t>(buffer), first);
    }
  });
}

}  // namespace

void decodeInterleavedFromFile(Volume& volume, const RawPayload& payload, int64_t firstVoxel, int64_t voxels) {
  const size_t voxelBytes = bytesPerVoxel(payload.type) * size_t(volume.channelCount());
  forEachPieceOfFile(payload, voxelBytes, voxels, [&](std::span<const uint8_t> bytes, int64_t first) {
    decodeInterleaved(volume, bytes, payload.type, payload.bigEndian, firstVoxel + first);
  });
}

void decodeChannelFromFile(Volume& volume, int channel, const RawPayload& payload, int64_t firstVoxel,
                           int64_t voxels) {
  forEachPieceOfFile(payload, bytesPerVoxel(payload.type), voxels, [&](std::span<const uint8_t> bytes, int64_t first) {
    decodeChannel(volume, channel, bytes, payload.type, payload.bigEndian, firstVoxel + first);
  });
}

void applyRescale(Volume& volume, double slope, double intercept) {
  if (slope == 1.0 && intercept == 0.0) return;
  for (int channel = 0; channel < volume.channelCount(); ++channel) {
    auto values = volume.channel(channel);
    parallelFor(0, int64_t(values.size()), 1 << 16, [&](int64_t begin, int64_t end) {
      for (int64_t index = begin; index < end; ++index)
        values[size_t(index)] = float(double(values[size_t(index)]) * slope + intercept);
    });
  }
}

}  // namespace fathom
