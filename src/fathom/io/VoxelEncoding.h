#pragma once
// The writers' side of VoxelDecoding: a Volume's channels as little-endian float32 bytes.
#include <cstdint>
#include <vector>

#include "fathom/volume/Volume.h"

namespace fathom {

// Voxel after voxel, channels fastest (NRRD, MetaImage).
std::vector<uint8_t> interleavedFloatBytes(const Volume& volume);
// Channel after channel (NIfTI's 4th dimension).
std::vector<uint8_t> planarFloatBytes(const Volume& volume);

}  // namespace fathom
