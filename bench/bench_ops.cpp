// Times every operation on a 256³ float32 volume (uniform noise scaled to 0..1000), whole-volume
// compute(), at 1 thread and at all threads. scripts/bench-ops.sh runs this beside the ITK and
// scipy peers and prints the ratios. Arguments: the usual Google Benchmark flags;
// FATHOM_BENCH_EDGE=<n> changes the edge length.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <random>
#include <thread>
#include <vector>

#include "fathom/core/Memory.h"
#include "fathom/core/Parallel.h"
#include "fathom/ops/OperationRegistry.h"

namespace {
using namespace fathom;

int64_t edge() {
  const char* text = std::getenv("FATHOM_BENCH_EDGE");
  return text ? std::atoll(text) : 256;
}

// Every buffer here comes from assignLarge, as the volumes and results of the engine do, so that
// the operations and the memory passes they are compared with run on the same kind of pages.
const std::vector<float>& noiseVolume() {
  static const std::vector<float> values = [] {
    std::vector<float> result;
    assignLarge(result, size_t(edge() * edge() * edge()));
    std::mt19937 generator(42);
    std::uniform_real_distribution<float> distribution(0.0f, 1000.0f);
    for (float& value : result) value = distribution(generator);
    return result;
  }();
  return values;
}

void runOperation(benchmark::State& state, std::string name, ParamMap params) {
  ThreadLimit limit(int(state.range(0)));
  const Index3 dims{edge(), edge(), edge()};
  SourceInfo source;
  source.grid.dims = dims;
  source.min = 0;
  source.max = 1000;
  auto op = createOperation(name, params, source, "bench (" + name + ")");
  ConstBlock input{boxOf(dims), noiseVolume().data()};
  if (op->needsWholeInput()) op->prepare(input);
  std::vector<float> output;
  assignLarge(output, noiseVolume().size());
  Block target{boxOf(dims), output.data()};
  for (auto _ : state) {
    op->compute(input, target);
    benchmark::DoNotOptimize(output.data());
    benchmark::ClobberMemory();
  }
  state.SetBytesProcessed(int64_t(state.iterations()) * dims.product() * int64_t(sizeof(float)) * 2);
  state.counters["threads"] = double(threadCount());
}

void threadCounts(benchmark::internal::Benchmark* bench) {
  int all = int(std::thread::hardware_concurrency());
  bench->ArgName("threads")->Arg(1);
  if (all > 1) bench->Arg(all);
  bench->Unit(benchmark::kMillisecond);
}

void threadArgs(benchmark::internal::Benchmark* bench) {
  threadCounts(bench);
  bench->UseRealTime()->MinTime(0.25);
}

// One parallel read+write pass over the volume: the floor for memory-bound operations.
void memoryPass(benchmark::State& state) {
  ThreadLimit limit(int(state.range(0)));
  const std::vector<float>& input = noiseVolume();
  std::vector<float> output;
  assignLarge(output, input.size());
  const int64_t slice = edge() * edge();
  for (auto _ : state) {
    parallelFor(0, edge(), 1, [&](int64_t z0, int64_t z1) {
      std::copy(input.begin() + z0 * slice, input.begin() + z1 * slice, output.begin() + z0 * slice);
    });
    benchmark::DoNotOptimize(output.data());
    benchmark::ClobberMemory();
  }
  state.counters["threads"] = double(threadCount());
}
BENCHMARK(memoryPass)->Name("runOperation/memory_pass")->Apply(threadArgs);

// The same pass over buffers 16 times larger, reported per 256³ worth of voxels. Where the last
// level cache holds a whole 256³ volume (some server parts hold 96 MiB or more per core complex),
// memory_pass above measures cache bandwidth, not memory bandwidth; this one cannot stay in cache.
void memoryPassUncached(benchmark::State& state) {
  ThreadLimit limit(int(state.range(0)));
  constexpr int64_t factor = 16;
  const int64_t chunk = edge() * edge();
  const int64_t count = chunk * edge() * factor;
  std::vector<float> input, output;
  assignLarge(input, size_t(count));
  assignLarge(output, size_t(count));
  std::fill(input.begin(), input.end(), 1.0f);
  for (auto _ : state) {
    auto start = std::chrono::steady_clock::now();
    parallelFor(0, count / chunk, 1, [&](int64_t c0, int64_t c1) {
      std::copy(input.begin() + c0 * chunk, input.begin() + c1 * chunk, output.begin() + c0 * chunk);
    });
    benchmark::DoNotOptimize(output.data());
    benchmark::ClobberMemory();
    std::chrono::duration<double> elapsed = std::chrono::steady_clock::now() - start;
    state.SetIterationTime(elapsed.count() / double(factor));
  }
  state.counters["threads"] = double(threadCount());
}
BENCHMARK(memoryPassUncached)
    ->Name("runOperation/memory_pass_uncached")
    ->Apply(threadCounts)
    ->UseManualTime()
    ->MinTime(1.0);

#define FATHOM_BENCH_OP(label, name, ...) \
  BENCHMARK_CAPTURE(runOperation, label, name, ParamMap{__VA_ARGS__})->Apply(threadArgs)

FATHOM_BENCH_OP(intensity_map, "intensity_map", {"points", ControlPoints{{100, 0}, {400, 900}, {800, 300}}});
FATHOM_BENCH_OP(window, "window", {"low", 200.0}, {"high", 700.0});
FATHOM_BENCH_OP(threshold, "threshold", {"low", 200.0}, {"high", 700.0});
FATHOM_BENCH_OP(equalize_4096, "equalize", {"bins", 4096.0});
FATHOM_BENCH_OP(gaussian_sigma1.5, "gaussian", {"sigma", 1.5});
FATHOM_BENCH_OP(mean_3, "mean", {"size", 3.0});
FATHOM_BENCH_OP(median_3, "median", {"size", 3.0});
FATHOM_BENCH_OP(median_5, "median", {"size", 5.0});
FATHOM_BENCH_OP(laplacian_sharpen, "laplacian_sharpen", {"strength", 0.5});
FATHOM_BENCH_OP(unsharp_3, "unsharp", {"k", 2.0}, {"size", 3.0});
FATHOM_BENCH_OP(gradient_magnitude, "gradient_magnitude");
FATHOM_BENCH_OP(diffusion_5, "diffusion", {"iterations", 5.0}, {"conductance", 50.0});
FATHOM_BENCH_OP(dilate_3, "dilate", {"size", 3.0});
FATHOM_BENCH_OP(erode_3, "erode", {"size", 3.0});

}  // namespace

BENCHMARK_MAIN();
