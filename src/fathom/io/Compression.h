#pragma once
// gzip/zlib and bzip2 payloads. Decompression never produces more than the caller expects, so a
// hostile stream cannot make it allocate without bound.
#include <cstdint>
#include <span>
#include <string>
#include <vector>

namespace fathom {

// Inflates a gzip or zlib stream (detected from its header; concatenated gzip members are
// joined). Stops at `maxBytes`; with `exact`, fewer bytes is an InputError ("<what>: ...").
std::vector<uint8_t> inflateBytes(std::span<const uint8_t> compressed, uint64_t maxBytes, bool exact,
                                  const std::string& what);
// The first `bytes` of a gzip or zlib stream (fewer if it is shorter), without inflating the
// rest to verify its checksum: a peek at a header, to be followed by an inflateBytes that verifies.
std::vector<uint8_t> inflatePrefix(std::span<const uint8_t> compressed, uint64_t bytes, const std::string& what);
// The same for a bzip2 stream (NRRD's bzip2 encoding).
std::vector<uint8_t> bunzip2Bytes(std::span<const uint8_t> compressed, uint64_t maxBytes, bool exact,
                                  const std::string& what);

// The compressors are in ParallelDeflate.h.

bool looksGzipped(std::span<const uint8_t> bytes);

}  // namespace fathom
