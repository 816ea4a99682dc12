#pragma once
// A view of float values laid out x-fastest over a box of voxel coordinates. Kernels read an
// input block that covers their output box grown by the operation's radius (clipped to the
// volume) and write an output block; coordinates are always the volume's own, so a brick and the
// whole volume are computed by the same code.
#include <cstdint>

#include "fathom/volume/Box.h"

namespace fathom {

template <class T>
struct BlockView {
  Box box;
  T* data = nullptr;

  Index3 size() const { return box.size(); }
  int64_t strideY() const { return box.size().x; }
  int64_t strideZ() const { return box.size().x * box.size().y; }
  T& at(int64_t x, int64_t y, int64_t z) const { return data[box.offset({x, y, z})]; }
  T* row(int64_t y, int64_t z) const { return data + box.offset({box.lower.x, y, z}); }
};

using Block = BlockView<float>;
using ConstBlock = BlockView<const float>;

inline ConstBlock asConst(const Block& block) { return {block.box, block.data}; }

}  // namespace fathom
