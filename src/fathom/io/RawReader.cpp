#include "fathom/io/RawReader.h"

#include "fathom/core/Error.h"
#include "fathom/io/FileBytes.h"
#include "fathom/io/VoxelDecoding.h"

namespace fathom {

Volume readRaw(const std::filesystem::path& path, const ReadOptions& options) {
  const std::string file = path.string();
  if (!options.rawDims || !options.rawType)
    throw ParameterError(file + ": a raw file needs its dimensions and voxel type (--dims X,Y,Z --type T)");
  if (options.rawChannels < 1) throw ParameterError(file + ": --channels must be positive");
  Grid grid;
  grid.dims = *options.rawDims;
  for (int axis = 0; axis < 3; ++axis)
    if (!(options.rawSpacing[axis] > 0)) throw ParameterError(file + ": --spacing values must be positive");
  grid.spacing = options.rawSpacing;
  uint64_t expected = payloadBytes(grid.dims, options.rawChannels, *options.rawType, file);
  uint64_t size = fileSizeOf(path);
  if (options.rawHeaderBytes > size) requirePayload(0, expected, file);
  requirePayload(size - options.rawHeaderBytes, expected, file);
  Volume volume = allocateVolume(grid, options.rawChannels, *options.rawType, file);
  decodeInterleavedFromFile(volume, {path, options.rawHeaderBytes, *options.rawType, options.rawBigEndian}, 0,
                            volume.voxelCount());
  volume.metadata["format"] = "raw";
  if (size - options.rawHeaderBytes > expected)
    volume.metadata["raw.trailing_bytes"] = std::to_string(size - options.rawHeaderBytes - expected);
  return volume;
}

}  // namespace fathom
