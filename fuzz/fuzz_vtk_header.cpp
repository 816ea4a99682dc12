// libFuzzer entry for the legacy VTK header parser and decoder, from memory.
// Any fathom::Error is an expected rejection; anything else (a crash, another exception, a sanitizer
// report, an allocation beyond the fuzzer's limit) is a finding.
#include <cstddef>
#include <cstdint>
#include <span>

#include "fathom/core/Error.h"
#include "fathom/io/VtkLegacyReader.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  try {
    fathom::decodeVtkLegacy(std::span<const uint8_t>(data, size), "fuzz.vtk");
  } catch (const fathom::Error&) {
  }
  return 0;
}
