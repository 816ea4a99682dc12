// libFuzzer entry for the VTK XML ImageData reader (XML, base64, zlib blocks), from memory.
// Any fathom::Error is an expected rejection; anything else (a crash, another exception, a sanitizer
// report, an allocation beyond the fuzzer's limit) is a finding.
#include <cstddef>
#include <cstdint>
#include <span>

#include "fathom/core/Error.h"
#include "fathom/io/VtiReader.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  try {
    fathom::decodeVti(std::span<const uint8_t>(data, size), "fuzz.vti");
  } catch (const fathom::Error&) {
  }
  return 0;
}
