#pragma once
// NIfTI-1 and NIfTI-2 (.nii, .nii.gz; the .hdr/.img pair too). Values are scaled by
// scl_slope/scl_inter (slope 0 means none); the sform is preferred over the qform when its code is
// positive, and both raw matrices are kept in the metadata. Coordinates stay in NIfTI's RAS+ space.
#include <array>
#include <cstdint>
#include <filesystem>
#include <span>
#include <string>

#include "fathom/volume/Volume.h"

namespace fathom {

struct NiftiHeader {
  int version = 1;          // 1 or 2
  bool swapped = false;     // the file's byte order differs from the host's
  bool singleFile = true;   // "n+1"/"n+2" (data in the same file) rather than "ni1"/"ni2" (.img)
  std::array<int64_t, 8> dim{};
  int datatype = 0;
  int bitpix = 0;
  std::array<double, 8> pixdim{};
  double voxOffset = 0;
  double sclSlope = 0, sclInter = 0;
  double calMin = 0, calMax = 0;  // the display range; unused when not calMin < calMax
  int qformCode = 0, sformCode = 0;
  std::array<double, 3> quaternion{};  // b, c, d
  std::array<double, 3> qoffset{};
  std::array<std::array<double, 4>, 3> srow{};
  int xyztUnits = 0;
  int intentCode = 0;
  std::string description;
};

// Parses the first 348 (NIfTI-1) or 540 (NIfTI-2) bytes; throws InputError naming `file` when
// they are not a valid header.
NiftiHeader parseNiftiHeader(std::span<const uint8_t> bytes, const std::string& file);

// Decodes a whole single-file image (header, extensions, data) held in memory.
Volume decodeNifti(std::span<const uint8_t> bytes, const std::string& file);

Volume readNifti(const std::filesystem::path& path);

}  // namespace fathom
