// libFuzzer entry for the NRRD header parser and attached-data decoder, from memory.
// Any fathom::Error is an expected rejection; anything else (a crash, another exception, a sanitizer
// report, an allocation beyond the fuzzer's limit) is a finding.
#include <cstddef>
#include <cstdint>
#include <span>

#include "fathom/core/Error.h"
#include "fathom/io/NrrdReader.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  try {
    fathom::decodeNrrd(std::span<const uint8_t>(data, size), "fuzz.nrrd");
  } catch (const fathom::Error&) {
  }
  return 0;
}
