// The parallel compressor's output read by zlib itself: gzip members through gzread (as ITK and
// teem read NRRD), the zlib stream through uncompress (one stream, as MetaImage readers expect).
#include <gtest/gtest.h>
#include <zlib.h>

#include <cstdio>
#include <filesystem>

#include "TestData.h"
#include "fathom/core/Parallel.h"
#include "fathom/io/ParallelDeflate.h"

namespace fathom {
namespace {

// Bytes that compress somewhat (a slow ramp under noise), so blocks have different sizes.
std::vector<uint8_t> sampleBytes(size_t count) {
  std::vector<uint8_t> bytes(count);
  uint32_t state = 12345;
  for (size_t index = 0; index < count; ++index) {
    state = state * 1664525u + 1013904223u;
    bytes[index] = uint8_t((index >> 12) + (state >> 29));
  }
  return bytes;
}

std::vector<uint8_t> gunzipWithGzread(const std::vector<uint8_t>& compressed, size_t expected) {
  auto folder = test::temporaryDirectory("parallel-deflate");
  auto path = folder / "data.gz";
  FILE* file = std::fopen(path.c_str(), "wb");
  std::fwrite(compressed.data(), 1, compressed.size(), file);
  std::fclose(file);
  gzFile gz = gzopen(path.c_str(), "rb");
  std::vector<uint8_t> output(expected + 16);
  int got = gzread(gz, output.data(), unsigned(output.size()));
  gzclose(gz);
  output.resize(size_t(std::max(got, 0)));
  return output;
}

// gzip members one after another, each inflated to its end by zlib.
size_t memberCount(const std::vector<uint8_t>& compressed) {
  size_t members = 0, at = 0;
  std::vector<uint8_t> sink(1 << 16);
  while (at < compressed.size()) {
    z_stream stream{};
    inflateInit2(&stream, 15 + 16);
    stream.next_in = const_cast<Bytef*>(compressed.data() + at);
    stream.avail_in = unsigned(compressed.size() - at);
    int status = Z_OK;
    while (status == Z_OK) {
      stream.next_out = sink.data();
      stream.avail_out = unsigned(sink.size());
      status = inflate(&stream, Z_NO_FLUSH);
    }
    at += stream.total_in;
    inflateEnd(&stream);
    if (status != Z_STREAM_END) return 0;
    ++members;
  }
  return members;
}

// Sizes around the batch (4 blocks of 1 MiB with two threads): within one block, several batches
// with a partial last one, and an exact multiple of the batch (the stream then ends after a full
// batch, with nothing left for the last call).
const size_t kSizes[] = {0, 1000, (size_t(11) << 20) / 2, size_t(4) << 20};

TEST(ParallelDeflate, GzipMembersReadBackThroughGzread) {
  ThreadLimit threads(2);
  for (size_t size : kSizes)
    for (int level : {1, 9}) {
      std::vector<uint8_t> data = sampleBytes(size);
      std::vector<uint8_t> compressed = gzipBytes(data, "test", level);
      EXPECT_EQ(gunzipWithGzread(compressed, data.size()), data) << size << " bytes, level " << level;
      // More than a block is more than one member: one inflate stops at the end of the first.
      z_stream stream{};
      inflateInit2(&stream, 15 + 16);
      std::vector<uint8_t> first(size + 1);
      stream.next_in = compressed.data();
      stream.avail_in = unsigned(compressed.size());
      stream.next_out = first.data();
      stream.avail_out = unsigned(first.size());
      EXPECT_EQ(inflate(&stream, Z_FINISH), Z_STREAM_END);
      EXPECT_EQ(stream.total_out, std::min(size, size_t(1) << 20)) << size;
      inflateEnd(&stream);
      // One member per block and no more (an empty member only for empty data).
      EXPECT_EQ(memberCount(compressed), std::max<size_t>(1, (size + (size_t(1) << 20) - 1) >> 20)) << size;
    }
}

TEST(ParallelDeflate, ZlibIsOneStreamWithTheAdlerOfAllTheData) {
  ThreadLimit threads(2);
  for (size_t size : kSizes)
    for (int level : {1, 6, 9}) {
      std::vector<uint8_t> data = sampleBytes(size);
      std::vector<uint8_t> compressed = zlibBytes(data, "test", level);
      std::vector<uint8_t> output(size + 16);
      uLongf produced = uLongf(output.size());
      ASSERT_EQ(uncompress(output.data(), &produced, compressed.data(), uLong(compressed.size())), Z_OK)
          << size << " bytes, level " << level;
      output.resize(produced);
      EXPECT_EQ(output, data) << size << " bytes, level " << level;
      // A flipped bit in the checksum is found by zlib.
      if (size > 0) {
        compressed.back() ^= 1;
        produced = uLongf(size + 16);
        std::vector<uint8_t> again(produced);
        EXPECT_EQ(uncompress(again.data(), &produced, compressed.data(), uLong(compressed.size())), Z_DATA_ERROR);
      }
    }
}

TEST(ParallelDeflate, PiecesOfAnySizeMakeTheSameBytes) {
  ThreadLimit threads(2);
  std::vector<uint8_t> data = sampleBytes((size_t(9) << 20) / 2);
  std::vector<uint8_t> whole = gzipBytes(data, "test", 1), pieces;
  ParallelDeflate deflate(ParallelDeflate::Format::Gzip, 1,
                          [&](std::span<const uint8_t> piece) { pieces.insert(pieces.end(), piece.begin(), piece.end()); },
                          "test");
  for (size_t first = 0; first < data.size(); first += 777777)
    deflate.write(std::span<const uint8_t>(data).subspan(first, std::min<size_t>(777777, data.size() - first)));
  deflate.finish();
  EXPECT_EQ(pieces, whole);
}

}  // namespace
}  // namespace fathom
