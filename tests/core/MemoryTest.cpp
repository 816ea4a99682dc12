#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <iterator>
#include <string>

#include "fathom/core/Error.h"
#include "fathom/core/Memory.h"
#include "fathom/volume/Volume.h"

namespace fathom {

TEST(Memory, CheckedProductDetectsOverflow) {
  EXPECT_EQ(checkedProduct({2, 3, 7}, "x"), 42u);
  EXPECT_THROW(checkedProduct({uint64_t(1) << 40, uint64_t(1) << 30}, "huge"), InputError);
}

TEST(Memory, VolumeRefusesMoreThanAvailableBeforeAllocating) {
  Grid grid;
  grid.dims = {100000, 100000, 100000};
  EXPECT_THROW(Volume(grid, 1, VoxelType::U8), OutOfMemoryError);
  grid.dims = {int64_t(1) << 40, int64_t(1) << 40, 1 << 20};
  EXPECT_THROW(Volume(grid, 1, VoxelType::U8), InputError);
}

// A volume's channel storage: zeros without a pass over them, copies that are copies, and a
// moved-from buffer that is empty rather than a size without memory.
TEST(Memory, ZeroedFloatsAreZeroCopiedAndMovedWhole) {
  ZeroedFloats values(size_t(3) << 20);
  ASSERT_EQ(values.size(), size_t(3) << 20);
  EXPECT_TRUE(std::all_of(values.data(), values.data() + values.size(), [](float value) { return value == 0.0f; }));
  values[12345] = 7;
  ZeroedFloats copy = values;
  values[12345] = 8;
  EXPECT_EQ(copy[12345], 7.0f);
  ZeroedFloats moved = std::move(copy);
  EXPECT_EQ(moved[12345], 7.0f);
  EXPECT_EQ(copy.size(), 0u);  // NOLINT(bugprone-use-after-move): what a moved-from buffer holds
  EXPECT_EQ(copy.data(), nullptr);
}

TEST(Memory, FormatBytes) {
  EXPECT_EQ(formatBytes(512), "512 B");
  EXPECT_EQ(formatBytes(1536), "1.5 KiB");
}

namespace {
// A counter of /proc/vmstat, or -1 when it cannot be read.
int64_t vmstat(const std::string& name) {
  std::ifstream stream("/proc/vmstat");
  std::string key;
  int64_t value = 0;
  while (stream >> key >> value)
    if (key == name) return value;
  return -1;
}
}  // namespace

TEST(Memory, LargeBuffersHoldTheirValuesAndUseHugePagesWhereTheKernelAllows) {
  constexpr size_t count = size_t(16) << 20;  // 64 MiB of floats
  std::vector<float> source(1000);
  for (size_t index = 0; index < source.size(); ++index) source[index] = float(index) * 0.5f;
  auto copy = makeLargeVector(source.size(), source.data());
  EXPECT_EQ(*copy, source);
  auto zeros = makeLargeVector(count);
  ASSERT_EQ(zeros->size(), count);
  EXPECT_EQ(std::count(zeros->begin(), zeros->end(), 0.0f), int64_t(count));

  std::ifstream mode("/sys/kernel/mm/transparent_hugepage/enabled");
  std::string modes((std::istreambuf_iterator<char>(mode)), std::istreambuf_iterator<char>());
  if (modes.find("[never]") != std::string::npos || modes.empty() || vmstat("thp_fault_alloc") < 0)
    GTEST_SKIP() << "transparent huge pages are off in this kernel";
  const int64_t allocatedBefore = vmstat("thp_fault_alloc"), fallbackBefore = vmstat("thp_fault_fallback");
  auto buffer = makeLargeBuffer(count);
  for (size_t index = 0; index < count; index += 1024) buffer[index] = 1.0f;  // first touch of every page
  const int64_t allocated = vmstat("thp_fault_alloc") - allocatedBefore;
  if (allocated == 0 && vmstat("thp_fault_fallback") > fallbackBefore)
    GTEST_SKIP() << "the kernel had no free huge pages";
  // 64 MiB holds 31 whole aligned 2 MiB pages at least; another thread may add a few of its own.
  EXPECT_GE(allocated, 31);
}

}  // namespace fathom
