#pragma once
// Which reader a path needs: by extension, confirmed (or overruled) by the file's magic bytes.
#include <cstdint>
#include <filesystem>
#include <span>
#include <string>

namespace fathom {

// "nrrd", "metaimage", "nifti", "tiff", "dicom", "vtk", "vti", "slc", or "" when unknown.
std::string formatFromExtension(const std::filesystem::path& path);
// The same from the first bytes of a file (at least 132 for DICOM's preamble), "" when unknown;
// gzip streams report "gzip".
std::string formatFromMagic(std::span<const uint8_t> prefix);

}  // namespace fathom
