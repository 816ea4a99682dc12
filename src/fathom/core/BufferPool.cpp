#include "fathom/core/BufferPool.h"

#include <algorithm>

#include "fathom/core/Memory.h"

namespace fathom {

std::shared_ptr<std::vector<float>> BufferPool::take(size_t count, const float* first) {
  std::unique_ptr<std::vector<float>> values;
  {
    std::lock_guard lock(mutex_);
    auto found = std::find_if(free_.begin(), free_.end(), [&](const auto& kept) { return kept->size() == count; });
    if (found != free_.end()) {
      values = std::move(*found);
      free_.erase(found);
    }
  }
  if (values) {
    if (first) std::copy(first, first + count, values->begin());
  } else {
    values = std::make_unique<std::vector<float>>();
    assignLarge(*values, count, first);
  }
  std::weak_ptr<BufferPool> pool = weak_from_this();
  return std::shared_ptr<std::vector<float>>(values.release(), [pool](std::vector<float>* returned) {
    if (auto alive = pool.lock()) alive->give(returned);
    else delete returned;
  });
}

void BufferPool::reserve(size_t count, size_t buffers) {
  for (size_t index = 0; index < buffers; ++index) {
    auto values = std::make_unique<std::vector<float>>();
    assignLarge(*values, count);  // zero-filled: every page touched now
    give(values.release());
  }
}

size_t BufferPool::kept() const {
  std::lock_guard lock(mutex_);
  return free_.size();
}

void BufferPool::give(std::vector<float>* values) {
  std::unique_ptr<std::vector<float>> owned(values);
  std::lock_guard lock(mutex_);
  if (free_.size() < capacity_) free_.push_back(std::move(owned));
}

}  // namespace fathom
