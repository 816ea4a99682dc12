#include "SyntheticMicroscopy.h"

#include <cmath>
#include <random>

namespace fathom::test {

SyntheticMicroscopy makeSyntheticMicroscopy(const SyntheticMicroscopyOptions& options) {
  std::mt19937 random(options.seed);
  std::uniform_real_distribution<double> unit(0, 1);
  const Index3 dims = options.dims;
  const Vec3 spacing = options.spacing;
  SyntheticMicroscopy result{Volume([&] {
                               Grid grid;
                               grid.dims = dims;
                               grid.spacing = spacing;
                               grid.unit = "µm";
                               return grid;
                             }(),
                                    options.channels, VoxelType::U16),
                             {},
                             {}};
  for (int channel = 0; channel < options.channels; ++channel) {
    int placed = 0;
    for (int attempt = 0; attempt < 2000 && placed < options.objectsPerChannel; ++attempt) {
      SyntheticObject object;
      object.radius = 0.6 + 1.4 * unit(random);
      object.brightness = 40 + 110 * unit(random);
      object.channel = channel;
      double margin[3] = {object.radius / spacing.x + 2, object.radius / spacing.y + 2, object.radius / spacing.z + 1};
      if (2 * margin[2] >= double(dims.z) || 2 * margin[0] >= double(dims.x)) continue;
      object.x = margin[0] + unit(random) * (double(dims.x) - 2 * margin[0]);
      object.y = margin[1] + unit(random) * (double(dims.y) - 2 * margin[1]);
      object.z = margin[2] + unit(random) * (double(dims.z) - 2 * margin[2]);
      bool overlaps = false;
      for (const SyntheticObject& other : result.objects) {
        if (other.channel != channel) continue;
        double dx = (object.x - other.x) * spacing.x, dy = (object.y - other.y) * spacing.y, dz = (object.z - other.z) * spacing.z;
        if (std::sqrt(dx * dx + dy * dy + dz * dz) < object.radius + other.radius + 0.4) overlaps = true;
      }
      if (overlaps) continue;
      result.objects.push_back(object);
      ++placed;
    }
    std::vector<uint8_t> truth(size_t(dims.product()), 0);
    std::span<float> values = result.volume.channel(channel);
    std::normal_distribution<double> read(0, options.readNoise);
    for (int64_t z = 0; z < dims.z; ++z)
      for (int64_t y = 0; y < dims.y; ++y)
        for (int64_t x = 0; x < dims.x; ++x) {
          double signal = 0;
          bool inside = false;
          for (const SyntheticObject& object : result.objects) {
            if (object.channel != channel) continue;
            double dx = (double(x) - object.x) * spacing.x, dy = (double(y) - object.y) * spacing.y,
                   dz = (double(z) - object.z) * spacing.z;
            double distance = std::sqrt(dx * dx + dy * dy + dz * dz);
            inside |= distance <= object.radius;
            signal += object.brightness / (1 + std::exp((distance - object.radius) / options.edgeWidth));
          }
          if (options.bleachLength > 0) signal *= std::exp(-double(z) / options.bleachLength);
          std::poisson_distribution<int> photons(options.background + signal);
          double counts = std::round(double(photons(random)) + read(random));
          size_t index = size_t((z * dims.y + y) * dims.x + x);
          values[index] = float(std::clamp(counts, 0.0, 65535.0));
          truth[index] = inside;
        }
    result.truth.push_back(std::move(truth));
  }
  return result;
}

}  // namespace fathom::test
