#pragma once
// VTK XML ImageData (.vti): ascii, inline base64 binary (header_type UInt32 or UInt64), appended
// raw or base64 data, vtkZLibDataCompressor's multi-block layout; several Pieces fill their
// extents; the active point-data scalars (else the first point-data array) are read.
#include <cstdint>
#include <filesystem>
#include <span>
#include <string>
#include <vector>

#include "fathom/volume/Volume.h"

namespace fathom {

// Base64 decoded group by group, so concatenated streams (VTK pads its header and its data
// separately) decode to the concatenation; white space is skipped. InputError on a bad character.
std::vector<uint8_t> decodeBase64(std::string_view text, const std::string& file, uint64_t maxBytes = UINT64_MAX);

Volume decodeVti(std::span<const uint8_t> bytes, const std::string& file);
Volume readVti(const std::filesystem::path& path);

}  // namespace fathom
