#pragma once
// Volume-sized float vectors that come back when their last user lets go, to serve the next
// request of the same size without fresh pages. A fresh page's first touch costs more than a
// step's kernel on it on virtual machines (Memory.h); an interactive level that recomputes a few
// whole steps per edit (Session::previewField) would pay that on every edit. Thread-safe.
#include <cstddef>
#include <memory>
#include <mutex>
#include <vector>

namespace fathom {

class BufferPool : public std::enable_shared_from_this<BufferPool> {
 public:
  // Keeps at most `capacity` vectors; make it with std::make_shared (vectors find their way back
  // through a weak pointer, and are simply freed once the pool is gone).
  explicit BufferPool(size_t capacity) : capacity_(capacity) {}

  // `count` floats, each either a copy of [first, first + count) or, without `first`,
  // unspecified (a returned vector holds what its last user left): callers overwrite all of it.
  std::shared_ptr<std::vector<float>> take(size_t count, const float* first = nullptr);
  // Faults in `buffers` vectors of `count` floats now, so that the first takes find them ready.
  void reserve(size_t count, size_t buffers);
  size_t kept() const;

 private:
  void give(std::vector<float>* values);
  mutable std::mutex mutex_;
  std::vector<std::unique_ptr<std::vector<float>>> free_;
  size_t capacity_;
};

}  // namespace fathom
