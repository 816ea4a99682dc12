#pragma once
// Headerless raw voxels, described entirely by ReadOptions (--dims, --type, --spacing, --endian,
// --header-bytes, --channels); channels are interleaved (fastest).
#include <filesystem>

#include "fathom/io/VolumeIO.h"

namespace fathom {

Volume readRaw(const std::filesystem::path& path, const ReadOptions& options);

}  // namespace fathom
