#pragma once
// Loading and storing binary header fields in either byte order.
#include <algorithm>
#include <cstdint>
#include <cstring>

namespace fathom {

template <class T>
T loadValue(const uint8_t* bytes, bool swap) {
  uint8_t raw[sizeof(T)];
  std::memcpy(raw, bytes, sizeof(T));
  if (swap) std::reverse(raw, raw + sizeof(T));
  T value;
  std::memcpy(&value, raw, sizeof(T));
  return value;
}

template <class T>
void storeValue(uint8_t* bytes, T value, bool swap = false) {
  uint8_t raw[sizeof(T)];
  std::memcpy(raw, &value, sizeof(T));
  if (swap) std::reverse(raw, raw + sizeof(T));
  std::memcpy(bytes, raw, sizeof(T));
}

}  // namespace fathom
