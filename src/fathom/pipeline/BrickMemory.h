#pragma once
// Where the brick cache's entries keep their values: slots carved from 2 MiB slabs backed by huge
// pages, handed back to a free list when an entry dies and reused by the next entry of that size.
// Why: an entry of a 32^3 brick is 128 KiB, which glibc maps fresh for every entry and faults in
// page by page (32 faults; about 7 us each on virtual machines); every edit recomputes a step's
// bricks, so that was 16384 faults per step and edit on a 256^3 volume. Slabs are returned to
// the system only when the cache (and the last entry) is gone, so the memory held is the peak of
// the live entries, which the cache's budget bounds. Thread-safe.
#include <cstddef>
#include <map>
#include <memory>
#include <mutex>
#include <vector>

namespace fathom {

class BrickMemory {
 public:
  BrickMemory() = default;
  ~BrickMemory();
  BrickMemory(const BrickMemory&) = delete;
  BrickMemory& operator=(const BrickMemory&) = delete;

  // Room for `count` floats, uninitialized, until release(pointer, count).
  float* acquire(size_t count);
  void release(float* values, size_t count);

  size_t slabBytes() const;  // held in slabs, used or free

 private:
  static constexpr size_t kSlabBytes = size_t(2) << 20;
  struct Slab {
    void* memory;
  };
  mutable std::mutex mutex_;
  std::map<size_t, std::vector<float*>> free_;  // by slot size in floats (a brick shape)
  std::vector<Slab> slabs_;
};

}  // namespace fathom
