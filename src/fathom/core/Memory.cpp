#include "fathom/core/Memory.h"

#include <sys/mman.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <new>
#include <limits>
#include <sstream>
#include <string>

#include "fathom/core/Error.h"

namespace fathom {
namespace {
uint64_t readMeminfoField(const std::string& field) {
  std::ifstream meminfo("/proc/meminfo");
  std::string key;
  uint64_t kibibytes = 0;
  std::string unit;
  while (meminfo >> key >> kibibytes >> unit)
    if (key == field + ":") return kibibytes * 1024;
  return 0;
}
}  // namespace

uint64_t availableMemoryBytes() {
  if (uint64_t bytes = readMeminfoField("MemAvailable")) return bytes;
  long pages = sysconf(_SC_AVPHYS_PAGES);
  long pageSize = sysconf(_SC_PAGESIZE);
  return pages > 0 && pageSize > 0 ? uint64_t(pages) * uint64_t(pageSize) : 0;
}

uint64_t totalMemoryBytes() {
  if (uint64_t bytes = readMeminfoField("MemTotal")) return bytes;
  long pages = sysconf(_SC_PHYS_PAGES);
  long pageSize = sysconf(_SC_PAGESIZE);
  return pages > 0 && pageSize > 0 ? uint64_t(pages) * uint64_t(pageSize) : 0;
}

uint64_t checkedProduct(std::initializer_list<uint64_t> factors, std::string_view what) {
  uint64_t product = 1;
  for (uint64_t factor : factors) {
    if (factor != 0 && product > std::numeric_limits<uint64_t>::max() / factor)
      throw InputError(std::string(what) + ": size overflows 64 bits");
    product *= factor;
  }
  return product;
}

void checkAllocation(uint64_t bytes, std::string_view what) {
  uint64_t available = availableMemoryBytes();
  if (available != 0 && bytes > available)
    throw OutOfMemoryError(std::string(what) + ": needs " + formatBytes(bytes) + " but only " +
                           formatBytes(available) + " of memory is available");
}

std::string formatBytes(uint64_t bytes) {
  static constexpr const char* units[] = {"B", "KiB", "MiB", "GiB", "TiB", "PiB"};
  double value = double(bytes);
  int unit = 0;
  while (value >= 1024.0 && unit < 5) {
    value /= 1024.0;
    ++unit;
  }
  char text[32];
  std::snprintf(text, sizeof text, unit == 0 ? "%.0f %s" : "%.1f %s", value, units[unit]);
  return text;
}

void adviseHugePages(void* data, size_t bytes) {
  constexpr uintptr_t hugePage = uintptr_t(2) << 20;
  const uintptr_t begin = (reinterpret_cast<uintptr_t>(data) + hugePage - 1) & ~(hugePage - 1);
  const uintptr_t end = (reinterpret_cast<uintptr_t>(data) + bytes) & ~(hugePage - 1);
  // A failure (no THP in this kernel) leaves ordinary pages: nothing to report.
  if (end > begin) (void)madvise(reinterpret_cast<void*>(begin), end - begin, MADV_HUGEPAGE);
}

std::unique_ptr<float[]> makeLargeBuffer(size_t count) {
  auto buffer = std::make_unique_for_overwrite<float[]>(count);
  adviseHugePages(buffer.get(), count * sizeof(float));
  return buffer;
}

ZeroedFloats::ZeroedFloats(size_t count) : size_(count) {
  if (count == 0) return;
  data_.reset(static_cast<float*>(std::calloc(count, sizeof(float))));
  if (!data_) throw std::bad_alloc();
  adviseHugePages(data_.get(), count * sizeof(float));
}

ZeroedFloats::ZeroedFloats(const ZeroedFloats& other) : ZeroedFloats(other.size_) {
  if (size_) std::memcpy(data_.get(), other.data_.get(), size_ * sizeof(float));
}

ZeroedFloats& ZeroedFloats::operator=(const ZeroedFloats& other) {
  if (this != &other) *this = ZeroedFloats(other);
  return *this;
}

void ZeroedFloats::Free::operator()(float* data) const { std::free(data); }

void assignLarge(std::vector<float>& values, size_t count, const float* first) {
  std::vector<float> fresh;
  fresh.reserve(count);
  adviseHugePages(fresh.data(), count * sizeof(float));
  if (first) fresh.assign(first, first + count);
  else fresh.resize(count);
  values = std::move(fresh);
}

std::shared_ptr<std::vector<float>> makeLargeVector(size_t count, const float* first) {
  auto values = std::make_shared<std::vector<float>>();
  assignLarge(*values, count, first);
  return values;
}

}  // namespace fathom
