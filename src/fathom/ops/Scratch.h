#pragma once
// Per-thread scratch memory for the kernels' row and slice buffers, reused across calls.
// Why not plain vectors: fresh large allocations are mmapped and every first touch of a page
// faults; on virtual machines (this one included) those faults cost more than the kernels
// themselves. Only leaf task bodies (which never wait on other tasks) may hold a scratch buffer,
// so a thread can never re-enter a buffer it is using. Internal to ops/.
#include <array>
#include <cstddef>
#include <vector>

namespace fathom::detail {

enum class ScratchSlot { Row, RowB, RowC, Ring, Count };

// A buffer of at least `count` values of type T (float, or double for kernels that keep double
// rows), private to the calling thread until it asks for the same slot and type again. Contents
// are unspecified.
template <class T = float>
T* scratch(ScratchSlot slot, size_t count) {
  thread_local std::array<std::vector<T>, size_t(ScratchSlot::Count)> buffers;
  auto& buffer = buffers[size_t(slot)];
  if (buffer.size() < count) buffer.resize(count);
  return buffer.data();
}

}  // namespace fathom::detail
