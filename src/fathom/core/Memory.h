#pragma once
#include <cstddef>
#include <cstdint>
#include <memory>
#include <string_view>
#include <utility>
#include <vector>

namespace fathom {

// Bytes of physical memory the OS reports as available now (MemAvailable), or 0 when unknown.
uint64_t availableMemoryBytes();
// Total physical memory, or 0 when unknown.
uint64_t totalMemoryBytes();

// Multiplies sizes and throws InputError (naming `what`) on overflow of 64 bits.
uint64_t checkedProduct(std::initializer_list<uint64_t> factors, std::string_view what);

// Throws OutOfMemoryError before an allocation of `bytes` that exceeds the available memory.
void checkAllocation(uint64_t bytes, std::string_view what);

// Volume-sized buffers. A fresh buffer is faulted in page by page when first written; with 4 KiB
// pages that is 16384 faults per 64 MiB, and on virtual machines (the benchmark machine included,
// about 7 us a fault) those cost more than computing a step on the buffer. These ask the kernel to
// back the buffer with transparent huge pages (2 MiB, 32 faults per 64 MiB) where it allows it
// ("madvise" or "always" in /sys/kernel/mm/transparent_hugepage/enabled); elsewhere they are
// plain allocations. Sparse buffers, of which only scattered pages are ever touched, should not
// use them: a huge page is zeroed whole on its first touch.
//
// Advises the whole 2 MiB pages inside [data, data + bytes); call it before the first write.
void adviseHugePages(void* data, size_t bytes);
// Uninitialized, like std::make_unique_for_overwrite.
std::unique_ptr<float[]> makeLargeBuffer(size_t count);
// `values` becomes `count` zeros, or a copy of [first, first + count), in fresh advised memory.
void assignLarge(std::vector<float>& values, size_t count, const float* first = nullptr);
std::shared_ptr<std::vector<float>> makeLargeVector(size_t count, const float* first = nullptr);

// A volume's channel: `count` zeros from calloc. Large blocks come fresh from the kernel and are
// zero already, so no pass is made over them: their pages are first touched by the first real
// write -- a reader's parallel decode -- instead of by a zero-fill on one thread (16384 page faults
// per 64 MiB before any work). Advised for huge pages, as makeLargeBuffer.
class ZeroedFloats {
 public:
  ZeroedFloats() = default;
  explicit ZeroedFloats(size_t count);
  ZeroedFloats(const ZeroedFloats& other);
  ZeroedFloats& operator=(const ZeroedFloats& other);
  // A moved-from buffer is empty (size 0), not a size without its memory.
  ZeroedFloats(ZeroedFloats&& other) noexcept : data_(std::move(other.data_)), size_(std::exchange(other.size_, 0)) {}
  ZeroedFloats& operator=(ZeroedFloats&& other) noexcept {
    data_ = std::move(other.data_);
    size_ = std::exchange(other.size_, 0);
    return *this;
  }

  float* data() { return data_.get(); }
  const float* data() const { return data_.get(); }
  size_t size() const { return size_; }
  float& operator[](size_t index) { return data_[index]; }
  float operator[](size_t index) const { return data_[index]; }

 private:
  struct Free {
    void operator()(float* data) const;
  };
  std::unique_ptr<float[], Free> data_;
  size_t size_ = 0;
};

// "1.5 MiB" and the like.
std::string formatBytes(uint64_t bytes);

}  // namespace fathom
