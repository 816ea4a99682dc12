// Frames per second of the ray caster: 512x512 images of a 256^3 volume in each mode, shaded,
// sample distance 0.5 voxel, all threads (FATHOM_THREADS to limit). The volume is read from
// FATHOM_BENCH_VOLUME (256^3 u8 raw, as scripts/bench-render.sh writes it for VTK too) or
// generated in code by the same formula. Steady-state frames: the renderer is built once, as an
// interactive session keeps it.
#include <benchmark/benchmark.h>

#include <cmath>
#include <cstdlib>
#include <ctime>
#include <fstream>
#include <memory>
#include <optional>

#include "fathom/core/Parallel.h"
#include "fathom/render/VolumeRenderer.h"

namespace {

using namespace fathom;
constexpr int kSize = 256;

// Shells, blobs and texture with empty space around them: what CT and microscopy volumes look
// like to a ray caster. bench/peers/make_volume.py computes the same values with numpy.
std::shared_ptr<std::vector<float>> makeVolume() {
  auto values = std::make_shared<std::vector<float>>(size_t(kSize) * kSize * kSize);
  if (const char* path = std::getenv("FATHOM_BENCH_VOLUME")) {
    std::ifstream stream(path, std::ios::binary);
    std::vector<unsigned char> bytes(values->size());
    stream.read(reinterpret_cast<char*>(bytes.data()), std::streamsize(bytes.size()));
    if (!stream) std::abort();
    for (size_t index = 0; index < bytes.size(); ++index) (*values)[index] = float(bytes[index]);
    return values;
  }
  const double centers[4][3] = {{0.2, 0.1, 0}, {-0.3, 0.2, 0.1}, {0, -0.3, -0.2}, {0.1, 0.1, 0.35}};
  parallelFor(0, kSize, 1, [&](int64_t begin, int64_t end) {
    for (int64_t z = begin; z < end; ++z)
      for (int64_t y = 0; y < kSize; ++y)
        for (int64_t x = 0; x < kSize; ++x) {
          double u[3] = {x / (kSize - 1.0) * 2 - 1, y / (kSize - 1.0) * 2 - 1, z / (kSize - 1.0) * 2 - 1};
          double r = std::sqrt(u[0] * u[0] + u[1] * u[1] + u[2] * u[2]);
          double value = 0.8 * std::exp(-std::pow((r - 0.6) / 0.05, 2));
          for (const auto& c : centers)
            value += 0.6 * std::exp(-((u[0] - c[0]) * (u[0] - c[0]) + (u[1] - c[1]) * (u[1] - c[1]) +
                                      (u[2] - c[2]) * (u[2] - c[2])) / 0.02);
          if (r < 0.6) value += 0.1 * std::pow(std::sin(8 * u[0]) * std::sin(8 * u[1]) * std::sin(8 * u[2]), 2);
          (*values)[size_t((z * kSize + y) * kSize + x)] = float(std::floor(255 * std::clamp(value, 0.0, 1.0)));
        }
  });
  return values;
}

struct Fixture {
  std::optional<ThreadLimit> limit;
  std::unique_ptr<VolumeRenderer> renderer;
  Fixture() {
    if (const char* threads = std::getenv("FATHOM_THREADS")) limit.emplace(std::atoi(threads));
    Grid grid;
    grid.dims = {kSize, kSize, kSize};
    auto field = std::make_shared<DenseField>(grid, makeVolume());
    ColoringSettings coloring;
    coloring.colormap = "viridis";
    coloring.range = std::array<double, 2>{0, 255};
    coloring.opacityPoints = {{0, 0}, {40, 0}, {255, 0.3}};  // the same table bench/peers/vtk_render.py uses
    renderer = std::make_unique<VolumeRenderer>(std::vector<RenderChannel>{{field, coloring, std::nullopt}});
  }
};

Fixture& fixture() {
  static Fixture instance;
  return instance;
}

void renderMode(benchmark::State& state, const char* mode) {
  RenderSettings settings;
  settings.mode = mode;
  settings.isoValues = {100};
  settings.view.width = settings.view.height = 512;
  settings.sampleDistance = 0.5;
  RenderStats stats;
  fixture().renderer->render(settings, &stats);  // first frame: learns the bricks, as VTK's first render does
  // Process CPU time over all threads too: on a shared machine wall time depends on the neighbors,
  // CPU seconds per frame much less (bench/peers/vtk_render.py reports the same).
  std::clock_t cpuStart = std::clock();
  for (auto _ : state) benchmark::DoNotOptimize(fixture().renderer->render(settings, &stats));
  double cpuSeconds = double(std::clock() - cpuStart) / CLOCKS_PER_SEC;
  state.counters["cpu_ms_per_frame"] = 1e3 * cpuSeconds / double(state.iterations());
  state.counters["fps"] = benchmark::Counter(double(state.iterations()), benchmark::Counter::kIsRate);
  state.counters["Msamples"] = double(stats.samples) / 1e6;
  state.counters["threads"] = threadCount();
}

BENCHMARK_CAPTURE(renderMode, dvr, "dvr")->Unit(benchmark::kMillisecond)->UseRealTime()->MinTime(2);
BENCHMARK_CAPTURE(renderMode, mip, "mip")->Unit(benchmark::kMillisecond)->UseRealTime()->MinTime(2);
BENCHMARK_CAPTURE(renderMode, minip, "minip")->Unit(benchmark::kMillisecond)->UseRealTime()->MinTime(2);
BENCHMARK_CAPTURE(renderMode, average, "average")->Unit(benchmark::kMillisecond)->UseRealTime()->MinTime(2);
BENCHMARK_CAPTURE(renderMode, attenuated_mip, "attenuated_mip")->Unit(benchmark::kMillisecond)->UseRealTime()->MinTime(2);
BENCHMARK_CAPTURE(renderMode, iso, "iso")->Unit(benchmark::kMillisecond)->UseRealTime()->MinTime(2);
BENCHMARK_CAPTURE(renderMode, boundary, "boundary")->Unit(benchmark::kMillisecond)->UseRealTime()->MinTime(2);

}  // namespace

BENCHMARK_MAIN();
