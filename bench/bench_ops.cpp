// Times every operation on a 256³ float32 volume (uniform noise scaled to 0..1000), whole-volume
// compute(), at 1 thread and at all threads. scripts/bench-ops.sh runs this beside the ITK and
// scipy peers and prints the ratios. Arguments: the usual Google Benchmark flags, or
// `--paired_scaling=<pairs>` alone for the scaling measured in pairs (pairedScaling below);
// FATHOM_BENCH_EDGE=<n> changes the edge length.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <random>
#include <string>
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

// One operation, ready to compute the whole noise volume into its own output again and again.
class OperationRun {
 public:
  OperationRun(const std::string& name, const ParamMap& params) {
    const Index3 dims{edge(), edge(), edge()};
    SourceInfo source;
    source.grid.dims = dims;
    source.min = 0;
    source.max = 1000;
    op_ = createOperation(name, params, source, "bench (" + name + ")");
    input_ = ConstBlock{boxOf(dims), noiseVolume().data()};
    if (op_->needsWholeInput()) op_->prepare(input_);
    assignLarge(output_, noiseVolume().size());
    target_ = Block{boxOf(dims), output_.data()};
  }
  void run() {
    op_->compute(input_, target_);
    benchmark::DoNotOptimize(output_.data());
    benchmark::ClobberMemory();
  }

 private:
  std::unique_ptr<Operation> op_;
  ConstBlock input_;
  std::vector<float> output_;
  Block target_;
};

void runOperation(benchmark::State& state, const std::string& name, const ParamMap& params) {
  ThreadLimit limit(int(state.range(0)));
  OperationRun run(name, params);
  for (auto _ : state) run.run();
  state.SetBytesProcessed(int64_t(state.iterations()) * edge() * edge() * edge() * int64_t(sizeof(float)) * 2);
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
struct UncachedPass {
  static constexpr int64_t factor = 16;
  std::vector<float> input, output;
  UncachedPass() {
    assignLarge(input, size_t(edge() * edge() * edge() * factor));
    assignLarge(output, input.size());
    std::fill(input.begin(), input.end(), 1.0f);
  }
  // Seconds per 256³ worth of voxels.
  double run() {
    const int64_t chunk = edge() * edge();
    auto start = std::chrono::steady_clock::now();
    parallelFor(0, int64_t(input.size()) / chunk, 1, [&](int64_t c0, int64_t c1) {
      std::copy(input.begin() + c0 * chunk, input.begin() + c1 * chunk, output.begin() + c0 * chunk);
    });
    benchmark::DoNotOptimize(output.data());
    benchmark::ClobberMemory();
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count() / double(factor);
  }
};

void memoryPassUncached(benchmark::State& state) {
  ThreadLimit limit(int(state.range(0)));
  UncachedPass pass;
  for (auto _ : state) state.SetIterationTime(pass.run());
  state.counters["threads"] = double(threadCount());
}
BENCHMARK(memoryPassUncached)
    ->Name("runOperation/memory_pass_uncached")
    ->Apply(threadCounts)
    ->UseManualTime()
    ->MinTime(1.0);

// The operations timed, once for both modes.
struct BenchStep {
  std::string label, name;
  ParamMap params;
};
const std::vector<BenchStep>& benchSteps() {
  static const std::vector<BenchStep> steps = {
      {"intensity_map", "intensity_map", {{"points", ControlPoints{{100, 0}, {400, 900}, {800, 300}}}}},
      {"window", "window", {{"low", 200.0}, {"high", 700.0}}},
      {"threshold", "threshold", {{"low", 200.0}, {"high", 700.0}}},
      {"equalize_4096", "equalize", {{"bins", 4096.0}}},
      {"gaussian_sigma1.5", "gaussian", {{"sigma", 1.5}}},
      {"mean_3", "mean", {{"size", 3.0}}},
      {"median_3", "median", {{"size", 3.0}}},
      {"median_5", "median", {{"size", 5.0}}},
      {"laplacian_sharpen", "laplacian_sharpen", {{"strength", 0.5}}},
      {"unsharp_3", "unsharp", {{"k", 2.0}, {"size", 3.0}}},
      {"gradient_magnitude", "gradient_magnitude", {}},
      {"diffusion_5", "diffusion", {{"iterations", 5.0}, {"conductance", 50.0}}},
      {"dilate_3", "dilate", {{"size", 3.0}}},
      {"erode_3", "erode", {{"size", 3.0}}},
  };
  return steps;
}

// Seconds per run of `run` on `threads` threads: the mean over as many runs as fill 0.2 s (at
// least one), after one run to warm up.
template <class Run>
double timed(int threads, Run&& run) {
  ThreadLimit limit(threads);
  run();
  int64_t count = 0;
  double total = 0;
  while (count == 0 || total < 0.2) {
    const auto start = std::chrono::steady_clock::now();
    run();
    total += std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    ++count;
  }
  return total / double(count);
}

// Scaling from 1 to all threads, measured in pairs: each pair times a step on one thread and
// then on all threads, back to back, so that a busy spell on this shared machine slows both of
// its runs alike; the figure is the median of the pairs' ratios. The Google Benchmark runs time
// the two thread counts minutes apart (in a random interleaving, which protects the ratios to
// the memory pass), and on a busy machine their scaling moved by up to 0.4 from one whole run
// to the next. Prints one JSON object per step.
int pairedScaling(int pairs) {
  const int all = int(std::thread::hardware_concurrency());
  // `perRun` converts a run's seconds into the seconds reported (the uncached pass's are per
  // 256³ of voxels).
  auto measure = [&](const std::string& label, auto&& run, double perRun) {
    std::vector<double> one, many, ratios;
    for (int pair = 0; pair < pairs; ++pair) {
      one.push_back(timed(1, run) * perRun);
      many.push_back(timed(all, run) * perRun);
      ratios.push_back(one.back() / many.back());
    }
    auto quantile = [](std::vector<double> values, double q) {
      std::sort(values.begin(), values.end());
      return values[size_t(q * double(values.size() - 1) + 0.5)];
    };
    std::printf(
        "{\"name\": \"%s\", \"threads\": %d, \"one\": %.6g, \"all\": %.6g, \"scaling\": %.4g, "
        "\"scaling_low\": %.4g, \"scaling_high\": %.4g}\n",
        label.c_str(), all, quantile(one, 0.5), quantile(many, 0.5), quantile(ratios, 0.5), quantile(ratios, 0.25),
        quantile(ratios, 0.75));
    std::fflush(stdout);
  };
  {
    UncachedPass pass;
    measure(
        "memory_pass_uncached", [&] { pass.run(); }, 1.0 / UncachedPass::factor);
  }
  for (const BenchStep& step : benchSteps()) {
    OperationRun run(step.name, step.params);
    measure(
        step.label, [&] { run.run(); }, 1.0);
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc == 2 && std::strncmp(argv[1], "--paired_scaling=", 17) == 0) {
    const int pairs = std::atoi(argv[1] + 17);
    if (pairs < 1) {
      std::fprintf(stderr, "bench_ops: --paired_scaling needs a number of pairs, at least 1\n");
      return 2;
    }
    return pairedScaling(pairs);
  }
  for (const BenchStep& step : benchSteps())
    benchmark::RegisterBenchmark(("runOperation/" + step.label).c_str(), [&step](benchmark::State& state) {
      runOperation(state, step.name, step.params);
    })->Apply(threadArgs);
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
