#pragma once
// The writers' side of VoxelDecoding: a Volume's channels as little-endian float32 bytes, handed
// over in pieces so that no writer makes a volume-sized copy. A channel on a little-endian host is
// handed over as its own memory; interleaving several channels (or swapping bytes) fills pieces of
// one reused buffer, in parallel.
#include <cstdint>
#include <functional>
#include <span>

#include "fathom/volume/Volume.h"

namespace fathom {

using BytesConsumer = std::function<void(std::span<const uint8_t>)>;
// The fraction of the volume handed over so far, after each piece (a writer's progress bar).
using ProgressReport = std::function<void(double fraction)>;

// Voxel after voxel, channels fastest (NRRD, MetaImage), in pieces of at most 8 MiB.
void forEachInterleavedFloatPiece(const Volume& volume, const BytesConsumer& consume,
                                  const ProgressReport& progress = {});
// Channel after channel (NIfTI's 4th dimension), in pieces of at most 8 MiB.
void forEachPlanarFloatPiece(const Volume& volume, const BytesConsumer& consume, const ProgressReport& progress = {});

}  // namespace fathom
