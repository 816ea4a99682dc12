// libFuzzer entry for the MetaImage header parser and LOCAL-data decoder, from memory.
// Any fathom::Error is an expected rejection; anything else (a crash, another exception, a sanitizer
// report, an allocation beyond the fuzzer's limit) is a finding.
#include <cstddef>
#include <cstdint>
#include <span>

#include "fathom/core/Error.h"
#include "fathom/io/MetaImageReader.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  try {
    fathom::decodeMetaImage(std::span<const uint8_t>(data, size), "fuzz.mha");
  } catch (const fathom::Error&) {
  }
  return 0;
}
