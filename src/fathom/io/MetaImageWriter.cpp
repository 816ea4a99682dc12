// MetaImage: .mha with the data inside (LOCAL), or .mhd plus a .raw/.zraw data file next to it;
// float32 little-endian, zlib-compressed when asked (--compress); orientation as TransformMatrix.

#include <optional>
#include <vector>

#include "fathom/core/Error.h"
#include "fathom/io/HeaderText.h"
#include "fathom/io/OutputFile.h"
#include "fathom/io/ParallelDeflate.h"
#include "fathom/io/VolumeWriters.h"
#include "fathom/io/VoxelEncoding.h"

namespace fathom {
namespace {

// The voxels as the file holds them: their own memory (or pieces of a reused buffer) when not
// compressed; compressed, the pieces are kept, since the header states their size before them.
class MetaImageData {
 public:
  MetaImageData(const Volume& volume, int level, const std::string& name, const ProgressReport& progress)
      : volume_(volume), progress_(progress) {
    if (level <= 0) return;
    compressed_.emplace();
    ParallelDeflate deflate(ParallelDeflate::Format::Zlib, level,
                            [&](std::span<const uint8_t> piece) {
                              compressed_->emplace_back(piece.begin(), piece.end());
                              compressedBytes_ += piece.size();
                            },
                            name);
    forEachInterleavedFloatPiece(volume, [&](std::span<const uint8_t> piece) { deflate.write(piece); }, progress);
    deflate.finish();
  }
  bool compressed() const { return compressed_.has_value(); }
  uint64_t compressedBytes() const { return compressedBytes_; }
  void writeTo(FileSink& sink) const {
    if (!compressed_) {
      forEachInterleavedFloatPiece(volume_, [&](std::span<const uint8_t> piece) { sink.write(piece); }, progress_);
      return;
    }
    for (const auto& piece : *compressed_) sink.write(piece);
  }

 private:
  const Volume& volume_;
  const ProgressReport& progress_;
  std::optional<std::vector<std::vector<uint8_t>>> compressed_;
  uint64_t compressedBytes_ = 0;
};

}  // namespace

void writeMetaImage(const Volume& volume, const std::filesystem::path& target, const std::filesystem::path& finalPath,
                    int level, bool overwrite, const ProgressReport& progress) {
  const Grid& grid = volume.grid();
  const MetaImageData data(volume, level, finalPath.string(), progress);
  const bool compress = data.compressed();
  bool local = toLower(finalPath.extension().string()) != ".mhd";
  std::string header = "ObjectType = Image\nNDims = 3\nBinaryData = True\nBinaryDataByteOrderMSB = False\n";
  header += std::string("CompressedData = ") + (compress ? "True" : "False") + "\n";
  if (compress) header += "CompressedDataSize = " + std::to_string(data.compressedBytes()) + "\n";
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
    FileSink sink(target, finalPath);
    sink.write(header);
    data.writeTo(sink);
    sink.close();
    return;
  }
  std::filesystem::path dataPath = finalPath;
  dataPath.replace_extension(compress ? ".zraw" : ".raw");
  header += "ElementDataFile = " + dataPath.filename().string() + "\n";
  writeAtomically(dataPath, overwrite, [&](const std::filesystem::path& temporary) {
    FileSink sink(temporary, dataPath);
    data.writeTo(sink);
    sink.close();
  });
  writeFile(target, finalPath, header);
}

}  // namespace fathom
