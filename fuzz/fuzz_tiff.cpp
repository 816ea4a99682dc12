// libFuzzer entry for libtiff through fathom's TIFF reader (pages, strips, tiles, ImageJ/OME/tifffile descriptions), from memory.
// Any fathom::Error is an expected rejection; anything else (a crash, another exception, a sanitizer
// report, an allocation beyond the fuzzer's limit) is a finding.
#include <cstddef>
#include <cstdint>
#include <span>

#include "fathom/core/Error.h"
#include "fathom/io/TiffReader.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  try {
    fathom::decodeTiff(std::span<const uint8_t>(data, size), "fuzz.tif");
  } catch (const fathom::Error&) {
  }
  return 0;
}
