// The evaluation engine's benchmark (a fixed workload, not Google Benchmark's loop): for the
// chain median 3^3 -> gaussian sigma 1.5 -> laplacian_sharpen on a generated N^3 volume (256 by
// default) it reports
//   1. a full evaluation in each mode: time and peak memory (each in a forked child, so that the
//      peaks do not mix; the child streams integrated/hybrid slab by slab as `fathom apply` does),
//   2. a region of 10% of the volume, integrated on cold caches, versus a full reconstruction,
//   3. the same region after an edit of the last step's parameter (upstream steps cached) versus
//      a full reconstruction,
//   4. the hybrid cost model: for regions of several sizes, the time of each plan and the plan the
//      model picks.
// Usage: bench_engine [--size N] [--threads T]. Results go to stdout as text and one JSON line.
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <nlohmann/json.hpp>
#include <random>
#include <string>

#include "fathom/core/Parallel.h"
#include "fathom/ops/OperationRegistry.h"
#include "fathom/pipeline/CostModel.h"
#include "fathom/pipeline/Session.h"

using namespace fathom;
using Clock = std::chrono::steady_clock;

namespace {

double secondsSince(Clock::time_point start) { return std::chrono::duration<double>(Clock::now() - start).count(); }

// Smooth blobs plus noise, generated without the tasking layer (the parent forks before using it).
std::shared_ptr<const Volume> makeVolume(int64_t size) {
  Grid grid;
  grid.dims = {size, size, size};
  auto volume = std::make_shared<Volume>(grid, 1, VoxelType::F32);
  std::mt19937 random(42);
  std::uniform_real_distribution<float> noise(0.0f, 0.2f);
  const double frequency = 6.2831853 * 3 / double(size);
  for (int64_t z = 0; z < size; ++z)
    for (int64_t y = 0; y < size; ++y)
      for (int64_t x = 0; x < size; ++x)
        volume->at(x, y, z) = float(0.5 + 0.3 * std::sin(x * frequency) * std::cos(y * frequency) * std::sin(z * frequency)) +
                              noise(random);
  return volume;
}

std::vector<TransferStep> chain(double strength = 0.5) {
  return {{"median", {{"size", 3.0}}}, {"gaussian", {{"sigma", 1.5}}}, {"laplacian_sharpen", {{"strength", strength}}}};
}

// A full evaluation as `fathom apply` does it: whole when materialized, slab by slab otherwise.
void fullApply(Session& session, std::vector<float>& output) {
  auto evaluation = session.evaluation();
  const Grid& grid = session.volume().grid();
  if (evaluation->fullyMaterialized()) {
    auto values = evaluation->evaluateVolume();
    std::copy(values->begin(), values->end(), output.begin());
    return;
  }
  const int64_t slab = session.engine()->brickSize(), slice = grid.dims.x * grid.dims.y;
  for (int64_t z = 0; z < grid.dims.z; z += slab) {
    Box box{{0, 0, z}, {grid.dims.x, grid.dims.y, std::min(grid.dims.z, z + slab)}};
    evaluation->evaluate(box, std::span<float>(output).subspan(size_t(z * slice), size_t(box.voxelCount())), box);
    evaluation->releaseBelow(box.upper.z);
  }
}

struct ChildResult {
  double seconds = 0;
  double peakMiB = 0;
};

ChildResult measureInChild(int64_t size, EvaluationMode mode, int threads) {
  int pipeFd[2];
  if (pipe(pipeFd) != 0) std::abort();
  pid_t child = fork();
  if (child == 0) {
    close(pipeFd[0]);
    ThreadLimit limit(threads);
    auto volume = makeVolume(size);
    std::vector<float> output(size_t(volume->voxelCount()));
    SessionOptions options;
    options.mode = mode;
    options.expectedFraction = 1.0;
    // As `fathom apply` sizes it: three slabs per step.
    options.memoryBudget = std::max<uint64_t>(64ull << 20, 4 * 3 * uint64_t(size * size * 32 * 4));
    Session session(volume, Chain{chain()}, options);
    auto start = Clock::now();
    fullApply(session, output);
    double seconds = secondsSince(start);
    if (write(pipeFd[1], &seconds, sizeof seconds) != sizeof seconds) _exit(1);
    _exit(0);
  }
  close(pipeFd[1]);
  ChildResult result;
  if (read(pipeFd[0], &result.seconds, sizeof result.seconds) != sizeof result.seconds) result.seconds = -1;
  close(pipeFd[0]);
  int status = 0;
  rusage usage{};
  wait4(child, &status, 0, &usage);
  result.peakMiB = double(usage.ru_maxrss) / 1024.0;  // ru_maxrss is in KiB on Linux
  return result;
}

double timeRegion(Session& session, const Box& box) {
  std::vector<float> values(size_t(box.voxelCount()));
  auto start = Clock::now();
  session.evaluate(box, values);
  return secondsSince(start);
}

double timeReconstruction(const std::shared_ptr<const Volume>& volume, int repeats) {
  double best = 1e30;
  for (int repeat = 0; repeat < repeats; ++repeat) {
    Session session(volume, Chain{chain()}, {.mode = EvaluationMode::Reconstruct});
    auto start = Clock::now();
    session.evaluation()->evaluateVolume();
    best = std::min(best, secondsSince(start));
  }
  return best;
}

// A box of `fraction` of the volume, centered, as square in x-y as the brick grid allows.
Box centeredRegion(int64_t size, double fraction) {
  int64_t edge = std::max<int64_t>(1, int64_t(std::lround(std::cbrt(fraction) * double(size))));
  int64_t lower = (size - edge) / 2;
  return {{lower, lower, lower}, {lower + edge, lower + edge, lower + edge}};
}

}  // namespace

int main(int argc, char** argv) {
  int64_t size = 256;
  int threads = 0;
  for (int index = 1; index < argc; ++index) {
    if (!std::strcmp(argv[index], "--size") && index + 1 < argc) size = std::atoll(argv[++index]);
    else if (!std::strcmp(argv[index], "--threads") && index + 1 < argc) threads = std::atoi(argv[++index]);
    else {
      std::fprintf(stderr, "usage: bench_engine [--size N] [--threads T]\n");
      return 2;
    }
  }
  nlohmann::json report{{"size", size}, {"chain", "median size=3 -> gaussian sigma=1.5 -> laplacian_sharpen strength=0.5"}};
  std::printf("chain: median 3^3 -> gaussian sigma=1.5 -> laplacian_sharpen, volume %lld^3 float32 (%.0f MiB)\n",
              (long long)size, double(size * size * size * 4) / 1048576.0);

  // 1. Full evaluation per mode, each in its own process (before this process starts any threads).
  std::printf("\n1. full apply (own process each; peak = maximum resident set, source and output included)\n");
  for (auto mode : {EvaluationMode::Reconstruct, EvaluationMode::Integrated, EvaluationMode::Hybrid}) {
    ChildResult result = measureInChild(size, mode, threads);
    std::printf("   %-12s %7.2f s   peak %7.0f MiB\n", std::string(toString(mode)).c_str(), result.seconds, result.peakMiB);
    report["full"][std::string(toString(mode))] = {{"seconds", result.seconds}, {"peak_mib", result.peakMiB}};
  }

  ThreadLimit limit(threads);
  auto volume = makeVolume(size);
  const double reconstruction = timeReconstruction(volume, 2);
  report["reconstruct_seconds"] = reconstruction;

  // 2. A region of 10% of the volume, integrated on cold caches.
  const Box region{{size / 4, size / 4, size / 4},
                   {size / 4 + size / 2, size / 4 + size / 2, size / 4 + int64_t(std::lround(0.4 * double(size)))}};
  const double regionFraction = double(region.voxelCount()) / double(volume->voxelCount());
  double cold = 1e30, edited = 1e30;
  for (int repeat = 0; repeat < 2; ++repeat) {
    Session session(volume, Chain{chain()}, {.mode = EvaluationMode::Integrated});
    cold = std::min(cold, timeRegion(session, region));
    // 3. Edit the last step and evaluate the same region again: steps 1-2 come from the cache.
    session.setStepParameter(2, "strength", 0.8);
    edited = std::min(edited, timeRegion(session, region));
  }
  std::printf("\n2. region of %.1f%% of the volume, integrated (cold caches): %.3f s = %.3f of a full reconstruction "
              "(%.2f s); target <= 0.2\n",
              regionFraction * 100, cold, cold / reconstruction, reconstruction);
  std::printf("3. same region after editing the last step's strength: %.4f s = %.4f of a full reconstruction; "
              "target <= 0.05\n",
              edited, edited / reconstruction);
  report["region"] = {{"fraction", regionFraction}, {"integrated_seconds", cold}, {"ratio", cold / reconstruction}};
  report["edit_last_step"] = {{"seconds", edited}, {"ratio", edited / reconstruction}};

  // 4. The cost model: for each touched fraction, every prefix materialized (0 = integrated,
  //    3 = reconstruct), and the model's pick.
  std::printf("\n4. hybrid cost model: time to read a centered cube of fraction f, materializing the first k steps\n");
  std::printf("   %-6s %10s %10s %10s %10s   model picks  best\n", "f", "k=0", "k=1", "k=2", "k=3");
  std::vector<CostStep> costs;
  for (const auto& step : chain()) {
    auto op = createOperation(step.op, step.params, SourceInfo{volume->grid(), 0, 1}, step.op);
    costs.push_back({op->radius(), op->isPointwise()});
  }
  for (double fraction : {0.02, 0.1, 0.3, 0.6, 1.0}) {
    Box cube = fraction >= 1.0 ? volume->grid().bounds() : centeredRegion(size, fraction);
    std::vector<double> times;
    for (int prefix = 0; prefix <= 3; ++prefix) {
      SessionOptions options;
      options.mode = prefix == 0 ? EvaluationMode::Integrated : EvaluationMode::Hybrid;
      Chain tf{chain()};
      if (prefix > 0) {
        tf.groups.push_back({});
        for (int step = 0; step < prefix; ++step) tf.groups.back().push_back(step);
      }
      Session session(volume, tf, options);
      auto start = Clock::now();
      std::vector<float> values(size_t(cube.voxelCount()));
      session.evaluate(cube, values);
      times.push_back(secondsSince(start));
    }
    size_t pick = CostModel{}.materializedPrefix(costs, volume->dims(), 32, fraction);
    double estimate = CostModel{}.touchedFraction(costs, 0, volume->dims(), fraction);
    size_t best = size_t(std::min_element(times.begin(), times.end()) - times.begin());
    std::printf("   %-6.2f %10.3f %10.3f %10.3f %10.3f   k=%zu (%.3f s)  k=%zu (%.3f s)  t_0=%.2f\n", fraction, times[0],
                times[1], times[2], times[3], pick, times[pick], best, times[best], estimate);
    report["cost_model"].push_back(
        {{"fraction", fraction}, {"seconds_by_prefix", times}, {"pick", pick}, {"best", best}, {"t0", estimate}});
  }
  // Measured overhead: integrated over reconstructed time for the whole volume.
  {
    double integrated = report["cost_model"].back()["seconds_by_prefix"][0].get<double>();
    double reconstructed = report["cost_model"].back()["seconds_by_prefix"][3].get<double>();
    std::printf("   measured overhead (integrated / reconstructed, whole volume): %.2f (model uses %.2f)\n",
                integrated / reconstructed, CostModel{}.overhead);
  }
  std::printf("\n%s\n", report.dump().c_str());
  return 0;
}
