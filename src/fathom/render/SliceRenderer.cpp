#include "fathom/render/SliceRenderer.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "fathom/core/Error.h"
#include "fathom/core/Parallel.h"
#include "fathom/render/ColorTable.h"

namespace fathom {

Image renderSlice(Field& field, const ColoringSettings& coloring, std::array<double, 2> range, int axis,
                  int64_t index) {
  const Grid& grid = field.grid();
  if (axis < 0 || axis > 2) throw ParameterError("slice axis must be x, y or z");
  const char* axisName = axis == 0 ? "x" : axis == 1 ? "y" : "z";
  if (index < 0 || index >= grid.dims[axis])
    throw ParameterError("slice index " + std::to_string(index) + " is outside 0.." + std::to_string(grid.dims[axis] - 1) +
                         " along " + axisName);
  // In-plane axes: (horizontal, vertical) and whether the vertical one grows upwards.
  int horizontal = axis == 0 ? 1 : 0;
  int vertical = axis == 2 ? 1 : 2;
  bool upwards = axis != 2;
  Box box = grid.bounds();
  box.lower[axis] = index;
  box.upper[axis] = index + 1;
  field.ensure(box);

  double smallest = std::min(grid.spacing[horizontal], grid.spacing[vertical]);
  int width = std::max<int>(1, int(std::lround(double(grid.dims[horizontal]) * grid.spacing[horizontal] / smallest)));
  int height = std::max<int>(1, int(std::lround(double(grid.dims[vertical]) * grid.spacing[vertical] / smallest)));
  if (width > 65536 || height > 65536) throw ParameterError("slice image would be larger than 65536 pixels per side");
  ColorTable table(coloring, range[0], range[1]);
  std::span<const float> values = field.values();
  Image image(width, height);
  auto valueAt = [&](int64_t h, int64_t v) {
    Index3 p;
    p[axis] = index;
    p[horizontal] = h;
    p[vertical] = v;
    return values[size_t(grid.index(p.x, p.y, p.z))];
  };
  // Pixel centers map back to continuous voxel coordinates of each in-plane axis.
  auto source = [](int pixel, int pixels, int64_t voxels, int64_t& lower, int64_t& upper, float& weight) {
    double position = (pixel + 0.5) * double(voxels) / pixels - 0.5;
    position = std::clamp(position, 0.0, double(voxels - 1));
    lower = int64_t(position);
    upper = std::min<int64_t>(lower + 1, voxels - 1);
    weight = float(position - double(lower));
  };
  parallelFor(0, height, 16, [&](int64_t begin, int64_t end) {
    for (int64_t row = begin; row < end; ++row) {
      int64_t v0, v1;
      float wv;
      int pixelRow = upwards ? height - 1 - int(row) : int(row);
      source(int(row), height, grid.dims[vertical], v0, v1, wv);
      for (int column = 0; column < width; ++column) {
        int64_t h0, h1;
        float wh;
        source(column, width, grid.dims[horizontal], h0, h1, wh);
        float top = valueAt(h0, v0) + (valueAt(h1, v0) - valueAt(h0, v0)) * wh;
        float bottom = valueAt(h0, v1) + (valueAt(h1, v1) - valueAt(h0, v1)) * wh;
        const ColorTable::Entry& entry = table.lookup(top + (bottom - top) * wv);
        uint8_t* pixel = image.pixel(column, pixelRow);
        pixel[0] = uint8_t(std::lround(std::clamp(entry.r, 0.f, 1.f) * 255));
        pixel[1] = uint8_t(std::lround(std::clamp(entry.g, 0.f, 1.f) * 255));
        pixel[2] = uint8_t(std::lround(std::clamp(entry.b, 0.f, 1.f) * 255));
        pixel[3] = 255;
      }
    }
  });
  return image;
}

}  // namespace fathom
