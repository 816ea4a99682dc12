#pragma once
// Casting a frame's rays: image tiles of 16x16 pixels in parallel, each pixel's ray marched in
// the frame's mode (RayMarch.h) and put over the background.
#include <cstdint>

#include "fathom/core/CancelToken.h"
#include "fathom/render/FrameSetup.h"
#include "fathom/image/Image.h"

namespace fathom::raycast {

inline constexpr const char* kRenderCancelled = "render cancelled";

struct TraceCounters {
  int64_t rays = 0;     // rays that met the volume
  int64_t samples = 0;  // positions sampled
  int64_t skipped = 0;  // positions skipped in empty space
};

// Fills `image` (frame.width x frame.height). Throws CancelledError when `cancel` is cancelled
// (checked per image tile; tiles already started finish).
TraceCounters traceFrame(const FrameSetup& frame, Image& image, const CancelToken& cancel);

}  // namespace fathom::raycast
