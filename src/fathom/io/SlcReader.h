#pragma once
// SLC, the VolVis slice format (as vtkSLCReader reads it): magic 11111, sizes, bits per voxel (8),
// spacing, unit/origin/modality codes, a compression flag (1 = run-length encoded slices), an RGB
// icon that is skipped, then each slice as "<bytes> X" followed by its data.
#include <cstdint>
#include <filesystem>
#include <span>
#include <string>

#include "fathom/volume/Volume.h"

namespace fathom {

struct SlcHeader {
  Index3 dims{0, 0, 0};
  int bitsPerVoxel = 8;
  Vec3 spacing{1, 1, 1};
  int unit = 0, dataOrigin = 0, modality = 0, compression = 0;
  int64_t iconWidth = 0, iconHeight = 0;
  size_t dataOffset = 0;  // first slice's "<size> X"
};

SlcHeader parseSlcHeader(std::span<const uint8_t> bytes, const std::string& file);
Volume decodeSlc(std::span<const uint8_t> bytes, const std::string& file);
Volume readSlc(const std::filesystem::path& path);

}  // namespace fathom
