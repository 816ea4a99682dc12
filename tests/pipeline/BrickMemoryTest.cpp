#include <gtest/gtest.h>

#include <cstdint>
#include <vector>

#include "fathom/pipeline/BrickMemory.h"

namespace fathom {

TEST(BrickMemory, SlotsAreDisjointAlignedAndReused) {
  BrickMemory memory;
  constexpr size_t count = 32 * 32 * 32;  // 128 KiB: 16 slots in a 2 MiB slab
  std::vector<float*> slots;
  for (int index = 0; index < 40; ++index) {
    slots.push_back(memory.acquire(count));
    EXPECT_EQ(reinterpret_cast<uintptr_t>(slots.back()) % 64, 0u);
    for (size_t voxel = 0; voxel < count; ++voxel) slots.back()[voxel] = float(index);
  }
  // Every slot still holds what was written into it: no two overlap.
  for (int index = 0; index < 40; ++index)
    for (size_t voxel = 0; voxel < count; voxel += 97) ASSERT_EQ(slots[size_t(index)][voxel], float(index));
  EXPECT_EQ(memory.slabBytes(), size_t(3) * (2 << 20));  // 40 slots need ceil(40 / 16) slabs
  // A released slot is the next one of its size; other sizes get slabs of their own.
  memory.release(slots[7], count);
  EXPECT_EQ(memory.acquire(count), slots[7]);
  float* edge = memory.acquire(32 * 32 * 5);
  EXPECT_EQ(memory.slabBytes(), size_t(4) * (2 << 20));
  memory.release(edge, 32 * 32 * 5);
  // Bricks above half a slab are allocated on their own.
  float* large = memory.acquire(size_t(1) << 20);
  large[(size_t(1) << 20) - 1] = 1;
  EXPECT_EQ(memory.slabBytes(), size_t(4) * (2 << 20));
  memory.release(large, size_t(1) << 20);
  for (float* slot : slots) memory.release(slot, count);
}

}  // namespace fathom
