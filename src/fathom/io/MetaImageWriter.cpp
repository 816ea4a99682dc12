// MetaImage: .mha with the data inside (LOCAL), or .mhd plus a .raw/.zraw data file next to it;
// float32 little-endian, zlib-compressed unless asked not to; orientation as TransformMatrix.

#include "fathom/core/Error.h"
#include "fathom/io/Compression.h"
#include "fathom/io/HeaderText.h"
#include "fathom/io/OutputFile.h"
#include "fathom/io/VolumeWriters.h"
#include "fathom/io/VoxelEncoding.h"

namespace fathom {
namespace {

void writeBytes(const std::filesystem::path& target, const std::string& header, const std::vector<uint8_t>& data,
                const std::string& name) {
  writeFile(target, name, {std::span(reinterpret_cast<const uint8_t*>(header.data()), header.size()), data});
}

}  // namespace

void writeMetaImage(const Volume& volume, const std::filesystem::path& target, const std::filesystem::path& finalPath,
                    int level, bool overwrite) {
  const bool compress = level > 0;
  const Grid& grid = volume.grid();
  std::vector<uint8_t> data = interleavedFloatBytes(volume);
  if (compress) data = zlibBytes(data, finalPath.string(), level);
  bool local = toLower(finalPath.extension().string()) != ".mhd";
  std::string header = "ObjectType = Image\nNDims = 3\nBinaryData = True\nBinaryDataByteOrderMSB = False\n";
  header += std::string("CompressedData = ") + (compress ? "True" : "False") + "\n";
  if (compress) header += "CompressedDataSize = " + std::to_string(data.size()) + "\n";
  header += "TransformMatrix =";
  for (int axis = 0; axis < 3; ++axis)
    for (int row = 0; row < 3; ++row) {
      header += ' ';
      header += exactNumber(grid.direction[size_t(row * 3 + axis)]);
    }
  header += "\nOffset = ";
  header += joinNumbers({grid.origin.x, grid.origin.y, grid.origin.z}, " ");
  header += "\nCenterOfRotation = 0 0 0\nElementSpacing = ";
  header += joinNumbers({grid.spacing.x, grid.spacing.y, grid.spacing.z}, " ");
  header += "\nDimSize = " + std::to_string(grid.dims.x) + " " + std::to_string(grid.dims.y) + " " +
            std::to_string(grid.dims.z) + "\n";
  if (volume.channelCount() > 1) header += "ElementNumberOfChannels = " + std::to_string(volume.channelCount()) + "\n";
  header += "ElementType = MET_FLOAT\n";
  if (local) {
    header += "ElementDataFile = LOCAL\n";
    writeBytes(target, header, data, finalPath.string());
    return;
  }
  std::filesystem::path dataPath = finalPath;
  dataPath.replace_extension(compress ? ".zraw" : ".raw");
  header += "ElementDataFile = " + dataPath.filename().string() + "\n";
  writeAtomically(dataPath, overwrite, [&](const std::filesystem::path& temporary) {
    writeBytes(temporary, "", data, dataPath.string());
  });
  writeBytes(target, header, {}, finalPath.string());
}

}  // namespace fathom
