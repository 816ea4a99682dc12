#pragma once
// The render benchmarks' volume: shells, blobs and texture with empty space around them, what CT
// and microscopy volumes look like to a ray caster; 256^3, values 0..255. bench/peers/make_volume.py
// computes the same values with numpy for VTK. FATHOM_BENCH_VOLUME names a 256^3 u8 raw file to
// read instead.
#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <memory>
#include <vector>

#include "fathom/core/Parallel.h"

namespace fathom::bench {

constexpr int kVolumeSize = 256;

inline std::shared_ptr<std::vector<float>> makeBenchVolume() {
  constexpr int size = kVolumeSize;
  auto values = std::make_shared<std::vector<float>>(size_t(size) * size * size);
  if (const char* path = std::getenv("FATHOM_BENCH_VOLUME")) {
    std::ifstream stream(path, std::ios::binary);
    std::vector<unsigned char> bytes(values->size());
    stream.read(reinterpret_cast<char*>(bytes.data()), std::streamsize(bytes.size()));
    if (!stream) std::abort();
    for (size_t index = 0; index < bytes.size(); ++index) (*values)[index] = float(bytes[index]);
    return values;
  }
  const double centers[4][3] = {{0.2, 0.1, 0}, {-0.3, 0.2, 0.1}, {0, -0.3, -0.2}, {0.1, 0.1, 0.35}};
  parallelFor(0, size, 1, [&](int64_t begin, int64_t end) {
    for (int64_t z = begin; z < end; ++z)
      for (int64_t y = 0; y < size; ++y)
        for (int64_t x = 0; x < size; ++x) {
          double u[3] = {x / (size - 1.0) * 2 - 1, y / (size - 1.0) * 2 - 1, z / (size - 1.0) * 2 - 1};
          double r = std::sqrt(u[0] * u[0] + u[1] * u[1] + u[2] * u[2]);
          double value = 0.8 * std::exp(-std::pow((r - 0.6) / 0.05, 2));
          for (const auto& c : centers)
            value += 0.6 * std::exp(-((u[0] - c[0]) * (u[0] - c[0]) + (u[1] - c[1]) * (u[1] - c[1]) +
                                      (u[2] - c[2]) * (u[2] - c[2])) / 0.02);
          if (r < 0.6) value += 0.1 * std::pow(std::sin(8 * u[0]) * std::sin(8 * u[1]) * std::sin(8 * u[2]), 2);
          (*values)[size_t((z * size + y) * size + x)] = float(std::floor(255 * std::clamp(value, 0.0, 1.0)));
        }
  });
  return values;
}

}  // namespace fathom::bench
