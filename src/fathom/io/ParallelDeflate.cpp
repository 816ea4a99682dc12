#include "fathom/io/ParallelDeflate.h"

#include <libdeflate.h>
#include <zlib.h>

#include <algorithm>
#include <cstring>

#include "fathom/core/Error.h"
#include "fathom/core/Parallel.h"

namespace fathom {

namespace {
constexpr size_t kBlockBytes = size_t(1) << 20;
}

// One block's compressor and output, kept from block to block.
struct ParallelDeflate::Slot {
  libdeflate_compressor* gzip = nullptr;
  z_stream zlib{};
  bool zlibReady = false;
  std::vector<uint8_t> output;
  uint32_t adler = 1;
  const char* failure = nullptr;

  ~Slot() {
    if (gzip) libdeflate_free_compressor(gzip);
    if (zlibReady) deflateEnd(&zlib);
  }
};

ParallelDeflate::ParallelDeflate(Format format, int level, Consumer consume, std::string what)
    : format_(format), level_(std::clamp(level, 1, 9)), consume_(std::move(consume)), what_(std::move(what)) {
  // Two blocks per thread keep every core busy while the slowest block of a batch finishes.
  const size_t slots = size_t(std::max(2, 2 * threadCount()));
  for (size_t index = 0; index < slots; ++index) slots_.push_back(std::make_unique<Slot>());
  pending_.reserve(slots * kBlockBytes);
}

ParallelDeflate::~ParallelDeflate() = default;

void ParallelDeflate::write(std::span<const uint8_t> bytes) {
  if (finished_) throw Error(what_ + ": compressed after the end of its stream");
  const size_t capacity = slots_.size() * kBlockBytes;
  while (!bytes.empty()) {
    const size_t take = std::min(bytes.size(), capacity - pending_.size());
    pending_.insert(pending_.end(), bytes.begin(), bytes.begin() + ptrdiff_t(take));
    bytes = bytes.subspan(take);
    if (pending_.size() == capacity) compressPending(false);
  }
}

void ParallelDeflate::finish() {
  if (finished_) return;
  compressPending(true);
  finished_ = true;
}

void ParallelDeflate::compressPending(bool last) {
  if (format_ == Format::Zlib && !started_) {
    // CMF 0x78 (deflate, 32 KiB window) and FLG with the level's hint, (CMF*256 + FLG) % 31 == 0.
    const uint8_t header[2] = {0x78, uint8_t(level_ == 1 ? 0x01 : level_ < 6 ? 0x5e : level_ == 6 ? 0x9c : 0xda)};
    consume_(header);
  }
  started_ = true;
  const size_t blocks = (pending_.size() + kBlockBytes - 1) / kBlockBytes;
  // An empty gzip file is still one member; an empty zlib stream needs only its final block.
  const bool emptyGzip = format_ == Format::Gzip && blocks == 0 && last && !anyBlock_;
  anyBlock_ = anyBlock_ || blocks > 0;
  parallelFor(0, emptyGzip ? 1 : int64_t(blocks), 1, [&](int64_t begin, int64_t end) {
    for (int64_t block = begin; block < end; ++block) {
      Slot& slot = *slots_[size_t(block)];
      const char*& failure = slot.failure;
      failure = nullptr;
      const size_t first = size_t(block) * kBlockBytes;
      std::span<const uint8_t> input(pending_.data() + std::min(first, pending_.size()),
                                     std::min(kBlockBytes, pending_.size() - std::min(first, pending_.size())));
      if (format_ == Format::Gzip) {
        if (!slot.gzip) slot.gzip = libdeflate_alloc_compressor(level_);
        if (!slot.gzip) {
          failure = "cannot allocate a compressor";
          continue;
        }
        slot.output.resize(libdeflate_gzip_compress_bound(slot.gzip, input.size()));
        size_t size = libdeflate_gzip_compress(slot.gzip, input.data(), input.size(), slot.output.data(), slot.output.size());
        if (size == 0) failure = "compression failed";
        slot.output.resize(size);
        continue;
      }
      if (!slot.zlibReady) {
        if (deflateInit2(&slot.zlib, level_, Z_DEFLATED, -15, 8, Z_DEFAULT_STRATEGY) != Z_OK) {
          failure = "cannot initialize zlib";
          continue;
        }
        slot.zlibReady = true;
      } else {
        deflateReset(&slot.zlib);
      }
      slot.output.resize(deflateBound(&slot.zlib, uLong(input.size())) + 16);
      slot.zlib.next_in = const_cast<Bytef*>(input.data());
      slot.zlib.avail_in = unsigned(input.size());
      slot.zlib.next_out = slot.output.data();
      slot.zlib.avail_out = unsigned(slot.output.size());
      // A sync flush ends the block's deflate data on a byte boundary without marking it last, so
      // the blocks join into one stream.
      if (deflate(&slot.zlib, Z_SYNC_FLUSH) != Z_OK || slot.zlib.avail_in != 0) failure = "compression failed";
      slot.output.resize(slot.output.size() - slot.zlib.avail_out);
      slot.adler = uint32_t(adler32(1, input.data(), unsigned(input.size())));
    }
  });
  for (const auto& slot : slots_)
    if (slot->failure) throw Error(what_ + ": " + slot->failure);
  for (size_t block = 0; block < std::max<size_t>(blocks, emptyGzip ? 1 : 0); ++block) {
    Slot& slot = *slots_[block];
    consume_(slot.output);
    if (format_ == Format::Zlib) {
      const size_t size = std::min(kBlockBytes, pending_.size() - block * kBlockBytes);
      adler_ = uint32_t(adler32_combine(adler_, slot.adler, z_off_t(size)));
    }
  }
  pending_.clear();
  if (last && format_ == Format::Zlib) {
    // An empty final block with fixed codes (BFINAL 1, BTYPE 01, end of block), then the checksum.
    const uint8_t trailer[6] = {0x03, 0x00, uint8_t(adler_ >> 24), uint8_t(adler_ >> 16), uint8_t(adler_ >> 8),
                                uint8_t(adler_)};
    consume_(trailer);
  }
}

namespace {
std::vector<uint8_t> compressWhole(ParallelDeflate::Format format, std::span<const uint8_t> data,
                                   const std::string& what, int level) {
  std::vector<uint8_t> output;
  ParallelDeflate deflate(format, level, [&](std::span<const uint8_t> piece) { output.insert(output.end(), piece.begin(), piece.end()); },
                          what);
  deflate.write(data);
  deflate.finish();
  return output;
}
}  // namespace

std::vector<uint8_t> gzipBytes(std::span<const uint8_t> data, const std::string& what, int level) {
  return compressWhole(ParallelDeflate::Format::Gzip, data, what, level);
}

std::vector<uint8_t> zlibBytes(std::span<const uint8_t> data, const std::string& what, int level) {
  return compressWhole(ParallelDeflate::Format::Zlib, data, what, level);
}

}  // namespace fathom
