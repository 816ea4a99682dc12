#include "fathom/io/Compression.h"

#include <bzlib.h>
#include <libdeflate.h>
#include <zlib.h>

#include <algorithm>
#include <memory>
#include <optional>

#include "fathom/core/Error.h"
#include "fathom/core/Memory.h"

namespace fathom {
namespace {

// zlib counts in unsigned int; feed it at most this much at a time.
constexpr uint64_t kChunk = 1u << 30;

void checkComplete(uint64_t produced, uint64_t maxBytes, bool exact, const std::string& what) {
  if (exact && produced < maxBytes)
    throw InputError(what + ": compressed data is truncated or too short: it holds " + std::to_string(produced) +
                     " bytes, expected " + std::to_string(maxBytes));
}

uint64_t initialCapacity(uint64_t compressedBytes, uint64_t maxBytes) {
  return std::min<uint64_t>(maxBytes, std::max<uint64_t>(uint64_t(1) << 16, compressedBytes * 8));
}

// The output is complete, but a stream's checksum (gzip's CRC-32, zlib's Adler-32) follows its
// data: inflate on to the end of the stream, so that a flipped bit is found (zlib checks the sum
// when it reaches it) instead of read as other values. Bytes past the expected output are only
// decompressed to get there, at most 64 MiB of them; a stream longer than that is not checked.
void verifyTrailer(z_stream& stream, std::span<const uint8_t> compressed, uint64_t consumed, const std::string& what) {
  std::vector<uint8_t> scratch(1 << 16);
  uint64_t extra = 0;
  while (extra < (uint64_t(64) << 20)) {
    if (stream.avail_in == 0) {
      if (consumed >= compressed.size())
        throw InputError(what + ": compressed data is truncated (its end and checksum are missing)");
      uint64_t take = std::min<uint64_t>(kChunk, compressed.size() - consumed);
      stream.next_in = const_cast<Bytef*>(compressed.data() + consumed);
      stream.avail_in = unsigned(take);
      consumed += take;
    }
    stream.next_out = scratch.data();
    stream.avail_out = unsigned(scratch.size());
    int status = inflate(&stream, Z_NO_FLUSH);
    extra += scratch.size() - stream.avail_out;
    if (status == Z_STREAM_END) return;
    if (status != Z_OK && status != Z_BUF_ERROR)
      throw InputError(what + ": corrupt compressed data (" + std::string(stream.msg ? stream.msg : "checksum mismatch") + ")");
  }
}

}  // namespace

bool looksGzipped(std::span<const uint8_t> bytes) {
  return bytes.size() >= 2 && bytes[0] == 0x1f && bytes[1] == 0x8b;
}

namespace {

// Deflate expands at most about 1032 times; a stream claiming more cannot hold it.
constexpr uint64_t kDeflateRatio = 1032;

// The whole output at once with libdeflate, two to three times zlib's speed, when the size is
// known and the stream's members (gzip) or stream (zlib) end exactly at it. Empty when the stream
// is anything else -- shorter, longer, damaged -- and zlib's path below, which says what is wrong
// with bounded memory, takes it.
std::optional<std::vector<uint8_t>> inflateWhole(std::span<const uint8_t> compressed, uint64_t size) {
  if (compressed.size() < 2 || size == 0 || size / kDeflateRatio > compressed.size() + 64) return std::nullopt;
  std::unique_ptr<libdeflate_decompressor, void (*)(libdeflate_decompressor*)> decompressor(
      libdeflate_alloc_decompressor(), libdeflate_free_decompressor);
  if (!decompressor) return std::nullopt;
  std::vector<uint8_t> output(static_cast<size_t>(size));
  const bool gzip = looksGzipped(compressed);
  size_t consumed = 0, produced = 0;
  while (produced < output.size()) {
    size_t used = 0, got = 0;
    const std::span<const uint8_t> rest = compressed.subspan(consumed);
    const libdeflate_result result =
        gzip ? libdeflate_gzip_decompress_ex(decompressor.get(), rest.data(), rest.size(), output.data() + produced,
                                             output.size() - produced, &used, &got)
             : libdeflate_zlib_decompress_ex(decompressor.get(), rest.data(), rest.size(), output.data() + produced,
                                             output.size() - produced, &used, &got);
    if (result != LIBDEFLATE_SUCCESS) return std::nullopt;
    consumed += used;
    produced += got;
    // Another gzip member may follow (pigz, fathom's own writer, some NIfTI writers).
    if (produced < output.size() && !(gzip && looksGzipped(compressed.subspan(consumed)))) return std::nullopt;
  }
  return output;
}

// zlib's inflation, to at most `maxBytes`; with `verify`, on to the stream's checksum.
std::vector<uint8_t> inflateWithZlib(std::span<const uint8_t> compressed, uint64_t maxBytes, bool exact, bool verify,
                                     const std::string& what);

}  // namespace

std::vector<uint8_t> inflateBytes(std::span<const uint8_t> compressed, uint64_t maxBytes, bool exact,
                                  const std::string& what) {
  checkAllocation(maxBytes, what);
  if (exact)
    if (auto whole = inflateWhole(compressed, maxBytes)) return std::move(*whole);
  return inflateWithZlib(compressed, maxBytes, exact, true, what);
}

std::vector<uint8_t> inflatePrefix(std::span<const uint8_t> compressed, uint64_t bytes, const std::string& what) {
  checkAllocation(bytes, what);
  return inflateWithZlib(compressed, bytes, false, false, what);
}

namespace {

std::vector<uint8_t> inflateWithZlib(std::span<const uint8_t> compressed, uint64_t maxBytes, bool exact, bool verify,
                                     const std::string& what) {
  // Grow with the output actually produced: a short stream that claims a huge size must not make
  // us commit the memory first.
  std::vector<uint8_t> output(static_cast<size_t>(initialCapacity(compressed.size(), maxBytes)));
  z_stream stream{};
  // 15 + 32: accept a zlib or a gzip header.
  if (inflateInit2(&stream, 15 + 32) != Z_OK) throw Error(what + ": cannot initialize zlib");
  uint64_t consumed = 0, produced = 0;
  int status = Z_OK;
  while (produced < maxBytes) {
    if (stream.avail_in == 0) {
      if (consumed >= compressed.size()) break;
      uint64_t take = std::min<uint64_t>(kChunk, compressed.size() - consumed);
      stream.next_in = const_cast<Bytef*>(compressed.data() + consumed);
      stream.avail_in = unsigned(take);
      consumed += take;
    }
    if (produced == output.size()) output.resize(size_t(std::min<uint64_t>(maxBytes, output.size() * 2)));
    uint64_t room = std::min<uint64_t>(kChunk, output.size() - produced);
    stream.next_out = output.data() + produced;
    stream.avail_out = unsigned(room);
    status = inflate(&stream, Z_NO_FLUSH);
    produced += room - stream.avail_out;
    if (status == Z_STREAM_END) {
      // Another gzip member may follow (pigz and some NIfTI writers concatenate them).
      uint64_t remaining = stream.avail_in + (compressed.size() - consumed);
      if (remaining >= 2 && looksGzipped(compressed.subspan(compressed.size() - remaining))) {
        inflateReset(&stream);
        continue;
      }
      break;
    }
    if (status == Z_BUF_ERROR && stream.avail_in == 0 && consumed >= compressed.size()) break;
    if (status != Z_OK && status != Z_BUF_ERROR) {
      std::string message = stream.msg ? stream.msg : "error " + std::to_string(status);
      inflateEnd(&stream);
      throw InputError(what + ": corrupt compressed data (" + message + ")");
    }
  }
  if (verify && status != Z_STREAM_END && produced == maxBytes) {
    try {
      verifyTrailer(stream, compressed, consumed, what);
    } catch (...) {
      inflateEnd(&stream);
      throw;
    }
  }
  inflateEnd(&stream);
  checkComplete(produced, maxBytes, exact, what);
  output.resize(size_t(produced));
  return output;
}

}  // namespace

std::vector<uint8_t> bunzip2Bytes(std::span<const uint8_t> compressed, uint64_t maxBytes, bool exact,
                                  const std::string& what) {
  checkAllocation(maxBytes, what);
  std::vector<uint8_t> output(static_cast<size_t>(initialCapacity(compressed.size(), maxBytes)));
  bz_stream stream{};
  if (BZ2_bzDecompressInit(&stream, 0, 0) != BZ_OK) throw Error(what + ": cannot initialize bzip2");
  uint64_t consumed = 0, produced = 0;
  while (produced < maxBytes) {
    if (stream.avail_in == 0) {
      if (consumed >= compressed.size()) break;
      uint64_t take = std::min<uint64_t>(kChunk, compressed.size() - consumed);
      stream.next_in = reinterpret_cast<char*>(const_cast<uint8_t*>(compressed.data() + consumed));
      stream.avail_in = unsigned(take);
      consumed += take;
    }
    if (produced == output.size()) output.resize(size_t(std::min<uint64_t>(maxBytes, output.size() * 2)));
    uint64_t room = std::min<uint64_t>(kChunk, output.size() - produced);
    stream.next_out = reinterpret_cast<char*>(output.data() + produced);
    stream.avail_out = unsigned(room);
    int status = BZ2_bzDecompress(&stream);
    produced += room - stream.avail_out;
    if (status == BZ_STREAM_END) break;
    if (status != BZ_OK) {
      BZ2_bzDecompressEnd(&stream);
      throw InputError(what + ": corrupt bzip2 data (error " + std::to_string(status) + ")");
    }
  }
  BZ2_bzDecompressEnd(&stream);
  checkComplete(produced, maxBytes, exact, what);
  output.resize(size_t(produced));
  return output;
}

}  // namespace fathom
