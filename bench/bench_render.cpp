// Frames per second of the ray caster: 512x512 images of a 256^3 volume in each mode, shaded,
// sample distance 0.5 voxel, all threads (FATHOM_THREADS to limit). The volume is read from
// FATHOM_BENCH_VOLUME (256^3 u8 raw, as scripts/bench-render.sh writes it for VTK too) or
// generated in code by the same formula. Steady-state frames: the renderer is built once, as an
// interactive session keeps it. FATHOM_BENCH_SHADING=off renders unshaded, to see what shading costs.
#include <benchmark/benchmark.h>

#include <cmath>
#include <cstdlib>
#include <ctime>
#include <fstream>
#include <memory>
#include <optional>
#include <string>

#include "BenchVolume.h"
#include "fathom/core/Parallel.h"
#include "fathom/render/VolumeRenderer.h"

namespace {

using namespace fathom;
constexpr int kSize = bench::kVolumeSize;

struct Fixture {
  std::optional<ThreadLimit> limit;
  std::unique_ptr<VolumeRenderer> renderer;
  Fixture() {
    if (const char* threads = std::getenv("FATHOM_THREADS")) limit.emplace(std::atoi(threads));
    Grid grid;
    grid.dims = {kSize, kSize, kSize};
    auto field = std::make_shared<DenseField>(grid, bench::makeBenchVolume());
    ColoringSettings coloring;
    coloring.colormap = "viridis";
    if (const char* shading = std::getenv("FATHOM_BENCH_SHADING")) coloring.shading = std::string(shading) != "off";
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
