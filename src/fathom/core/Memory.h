#pragma once
#include <cstdint>
#include <string_view>

namespace fathom {

// Bytes of physical memory the OS reports as available now (MemAvailable), or 0 when unknown.
uint64_t availableMemoryBytes();
// Total physical memory, or 0 when unknown.
uint64_t totalMemoryBytes();

// Multiplies sizes and throws InputError (naming `what`) on overflow of 64 bits.
uint64_t checkedProduct(std::initializer_list<uint64_t> factors, std::string_view what);

// Throws OutOfMemoryError before an allocation of `bytes` that exceeds the available memory.
void checkAllocation(uint64_t bytes, std::string_view what);

// "1.5 MiB" and the like.
std::string formatBytes(uint64_t bytes);

}  // namespace fathom
