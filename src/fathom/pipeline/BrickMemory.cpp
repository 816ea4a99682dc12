#include "fathom/pipeline/BrickMemory.h"

#include <cstdlib>
#include <new>

#include "fathom/core/Memory.h"

namespace fathom {

BrickMemory::~BrickMemory() {
  for (const Slab& slab : slabs_) std::free(slab.memory);
}

float* BrickMemory::acquire(size_t count) {
  const size_t bytes = count * sizeof(float);
  // Bricks larger than half a slab (a brick size above 64) waste too much of one: plain memory.
  if (bytes > kSlabBytes / 2 || count == 0) return new float[count];
  std::lock_guard lock(mutex_);
  std::vector<float*>& slots = free_[count];
  if (slots.empty()) {
    void* memory = std::aligned_alloc(kSlabBytes, kSlabBytes);
    if (!memory) throw std::bad_alloc();
    adviseHugePages(memory, kSlabBytes);
    slabs_.push_back({memory});
    // Slots are rounded up to 64 bytes so that no two entries share a cache line.
    const size_t stride = (bytes + 63) / 64 * 64;
    for (size_t offset = 0; offset + bytes <= kSlabBytes; offset += stride)
      slots.push_back(reinterpret_cast<float*>(static_cast<char*>(memory) + offset));
  }
  float* slot = slots.back();
  slots.pop_back();
  return slot;
}

void BrickMemory::release(float* values, size_t count) {
  if (!values) return;
  if (count * sizeof(float) > kSlabBytes / 2 || count == 0) {
    delete[] values;
    return;
  }
  std::lock_guard lock(mutex_);
  free_[count].push_back(values);
}

size_t BrickMemory::slabBytes() const {
  std::lock_guard lock(mutex_);
  return slabs_.size() * kSlabBytes;
}

}  // namespace fathom
