// NRRD: one attached file, float32 little-endian, gzip when asked (--compress); geometry as space
// directions and space origin so orientation survives; channels as a leading "vector" axis.
#include <cstdio>

#include "fathom/core/Error.h"
#include "fathom/io/OutputFile.h"
#include "fathom/io/ParallelDeflate.h"
#include "fathom/io/VolumeWriters.h"
#include "fathom/io/VoxelEncoding.h"

namespace fathom {

int deflateLevel(WriteOptions::Compression compression) {
  switch (compression) {
    case WriteOptions::Compression::None: return 0;
    case WriteOptions::Compression::Fast: return 1;
    case WriteOptions::Compression::Best: return 9;
  }
  return 0;
}

std::string exactNumber(double value) {
  char text[40];
  std::snprintf(text, sizeof text, "%.17g", value);
  return text;
}

std::string joinNumbers(std::initializer_list<double> values, const char* separator) {
  // Appending (rather than "literal" + string) also avoids a GCC 12 -Wrestrict false positive.
  std::string text;
  for (double value : values) {
    if (!text.empty()) text.append(separator);
    text.append(exactNumber(value));
  }
  return text;
}

void writeNrrd(const Volume& volume, const std::filesystem::path& target, const std::filesystem::path& finalPath,
               int level, const ProgressReport& progress) {
  const bool compress = level > 0;
  const Grid& grid = volume.grid();
  const bool vector = volume.channelCount() > 1;
  std::string header = "NRRD0004\n# Complete NRRD file format specification at:\n"
                       "# http://teem.sourceforge.net/nrrd/format.html\ntype: float\n";
  header.append("dimension: ").append(vector ? "4" : "3").append("\n");
  // Name the space when the reader knew it, so RAS/LPS data keeps its meaning.
  auto space = volume.metadata.find("space");
  std::string spaceName = space == volume.metadata.end() ? "" : space->second;
  if (spaceName == "RAS") spaceName = "right-anterior-superior";
  if (spaceName == "LPS") spaceName = "left-posterior-superior";
  bool knownSpace = spaceName == "right-anterior-superior" || spaceName == "left-posterior-superior" ||
                    spaceName == "left-anterior-superior" || spaceName == "scanner-xyz" || spaceName == "3D-right-handed" ||
                    spaceName == "3D-left-handed";
  header += knownSpace ? std::string("space: ").append(spaceName).append("\n") : std::string("space dimension: 3\n");
  header += "sizes:";
  if (vector) header.append(" ").append(std::to_string(volume.channelCount()));
  for (int axis = 0; axis < 3; ++axis) header.append(" ").append(std::to_string(grid.dims[axis]));
  header += "\nspace directions:";
  if (vector) header += " none";
  for (int axis = 0; axis < 3; ++axis) {
    header += " (";
    for (int row = 0; row < 3; ++row) {
      if (row) header += ',';
      header += exactNumber(grid.direction[size_t(row * 3 + axis)] * grid.spacing[axis]);
    }
    header += ")";
  }
  header += "\nkinds:" + std::string(vector ? " vector" : "") + " domain domain domain\n";
  header += "endian: little\nencoding: " + std::string(compress ? "gzip" : "raw") + "\n";
  header += "space origin: (";
  header += joinNumbers({grid.origin.x, grid.origin.y, grid.origin.z}, ",");
  header += ")\n";
  if (!grid.unit.empty())
    header += "space units: \"" + grid.unit + "\" \"" + grid.unit + "\" \"" + grid.unit + "\"\n";
  header += "\n";
  FileSink sink(target, finalPath);
  sink.write(header);
  if (compress) {
    ParallelDeflate deflate(ParallelDeflate::Format::Gzip, level, [&](std::span<const uint8_t> piece) { sink.write(piece); },
                            finalPath.string());
    forEachInterleavedFloatPiece(volume, [&](std::span<const uint8_t> piece) { deflate.write(piece); }, progress);
    deflate.finish();
  } else {
    forEachInterleavedFloatPiece(volume, [&](std::span<const uint8_t> piece) { sink.write(piece); }, progress);
  }
  sink.close();
}

}  // namespace fathom
