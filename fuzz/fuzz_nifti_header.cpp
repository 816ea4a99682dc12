// libFuzzer entry for the NIfTI-1/NIfTI-2 header parser and decoder, from memory; gzip input is
// inflated first (at most 64 MiB), as readNifti does for .nii.gz.
// Any fathom::Error is an expected rejection; anything else is a finding.
#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include "fathom/core/Error.h"
#include "fathom/io/Compression.h"
#include "fathom/io/NiftiReader.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  try {
    std::span<const uint8_t> bytes(data, size);
    if (fathom::looksGzipped(bytes)) {
      std::vector<uint8_t> inflated = fathom::inflateBytes(bytes, uint64_t(64) << 20, false, "fuzz.nii.gz");
      fathom::decodeNifti(inflated, "fuzz.nii.gz");
    } else {
      fathom::decodeNifti(bytes, "fuzz.nii");
    }
  } catch (const fathom::Error&) {
  }
  return 0;
}
