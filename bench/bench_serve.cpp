// What a user of the explorer feels, measured through its HTTP API over loopback (a fixed
// workload, not Google Benchmark's loop): the 256^3 benchmark volume as u16, the chain
// median 3 -> gaussian sigma 1.5 -> laplacian_sharpen, shaded dvr at 768x768, as the page asks
// for it. A camera drag (40 preview frames, one request in flight, as the page sends them), the
// full image after the drag ends, a slider dragged through 10 values in a second (a preview after
// each change, the full image after the last), and an undo to an earlier value. Targets of the
// explorer's issue: drag >= 20 images/s and none slower than 100 ms; full <= 0.5 s after the drag;
// slider previews <= 100 ms, full <= 1 s after the last; undo full <= 0.3 s.
// Usage: bench_serve [--threads T]; prints text and one JSON line.
#include <httplib.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <thread>

#include "BenchVolume.h"
#include "fathom/core/Parallel.h"
#include "fathom/io/VolumeIO.h"
#include "fathom/server/ExplorerServer.h"

using namespace fathom;
using json = nlohmann::json;
using Clock = std::chrono::steady_clock;

namespace {

double msSince(Clock::time_point start) { return std::chrono::duration<double, std::milli>(Clock::now() - start).count(); }

json document(double sigma) {
  return {{"fathom", 1},
          {"steps", {{{"op", "median"}, {"size", 3}}, {{"op", "gaussian"}, {"sigma", sigma}}, {{"op", "laplacian_sharpen"}, {"strength", 0.5}}}},
          {"coloring", {{"colormap", "viridis"}, {"range", {0, 4080}}, {"opacity_points", {{0, 0}, {640, 0}, {4080, 0.3}}}}},
          {"render", {{"mode", "dvr"}}}};
}

}  // namespace

int main(int argc, char** argv) {
  std::optional<ThreadLimit> limit;
  for (int index = 1; index + 1 < argc; ++index)
    if (std::strcmp(argv[index], "--threads") == 0) limit.emplace(std::atoi(argv[index + 1]));

  auto values = bench::makeBenchVolume();
  Grid grid;
  grid.dims = {bench::kVolumeSize, bench::kVolumeSize, bench::kVolumeSize};
  Volume volume(grid, 1, VoxelType::U16);
  std::span<float> channel = volume.channel(0);
  for (size_t index = 0; index < channel.size(); ++index) channel[index] = std::round((*values)[index] * 16);
  std::filesystem::path folder = std::filesystem::temp_directory_path() / "fathom-bench-serve";
  std::filesystem::create_directories(folder);
  std::filesystem::path file = folder / "volume.nii";
  std::filesystem::remove(file);
  writeVolume(volume, file);

  ServerOptions options;
  options.port = 0;
  options.files = {file};
  ExplorerServer server(options);
  int port = server.bind();
  std::thread serving([&] { server.run(); });
  httplib::Client client("127.0.0.1", port);
  client.set_keep_alive(true);
  client.set_tcp_nodelay(true);  // as browsers do
  client.set_read_timeout(120);
  httplib::Headers headers{{"X-Fathom-Token", server.token()}};

  double azimuth = 30;
  auto render = [&](const json& doc, const std::string& quality) {
    json body{{"document", doc}, {"view", {{"azimuth", azimuth}, {"elevation", 20}}}, {"width", 768}, {"height", 768},
              {"quality", quality}, {"format", "jpeg"}, {"client", "bench"}};
    auto start = Clock::now();
    auto answer = client.Post("/api/render", headers, body.dump(), "application/json");
    double ms = msSince(start);
    if (!answer || answer->status != 200) {
      std::fprintf(stderr, "bench_serve: render failed: %s\n", answer ? answer->body.c_str() : "no answer");
      std::exit(1);
    }
    if (std::getenv("FATHOM_BENCH_VERBOSE"))
      std::printf("%s %.1f ms: %s\n", quality.c_str(), ms, answer->get_header_value("X-Fathom-Timings").c_str());
    return ms;
  };

  double cold = render(document(1.5), "preview");
  cold = std::max(cold, render(document(1.5), "full"));
  // Camera drag: previews back to back, then the full image where it stopped.
  std::vector<double> drag;
  auto dragStart = Clock::now();
  for (int frame = 0; frame < 40; ++frame) {
    azimuth += 3;
    drag.push_back(render(document(1.5), "preview"));
  }
  double dragRate = 40 / (msSince(dragStart) / 1000);
  double afterDrag = render(document(1.5), "full");
  // A slider through 10 values in a second: one change every 100 ms, a preview after each.
  std::vector<double> slider;
  for (int step = 1; step <= 10; ++step) {
    auto start = Clock::now();
    slider.push_back(render(document(1.5 + 0.1 * step), "preview"));
    std::this_thread::sleep_for(std::chrono::milliseconds(std::max(0, int(100 - msSince(start)))));
  }
  double afterSlider = render(document(2.5), "full");
  double undo = render(document(1.5), "full");

  server.stop();
  serving.join();
  std::filesystem::remove(file);

  double dragWorst = *std::max_element(drag.begin(), drag.end());
  double sliderWorst = *std::max_element(slider.begin(), slider.end());
  std::printf("explorer over loopback, 256^3 u16, median 3 -> gaussian 1.5 -> laplacian_sharpen, dvr 768x768, %d threads\n",
              threadCount());
  std::printf("  first image (cold)              %7.0f ms\n", cold);
  std::printf("  camera drag                     %7.1f images/s (target >= 20), slowest %.0f ms (target <= 100)\n", dragRate, dragWorst);
  std::printf("  full image after the drag       %7.0f ms (target <= 500)\n", afterDrag);
  std::printf("  slider, preview after a change  %7.0f ms slowest (target <= 100)\n", sliderWorst);
  std::printf("  full image after the slider     %7.0f ms (target <= 1000)\n", afterSlider);
  std::printf("  undo to an earlier value, full  %7.0f ms (target <= 300)\n", undo);
  json result{{"threads", threadCount()}, {"cold_ms", cold}, {"drag_images_per_s", dragRate}, {"drag_worst_ms", dragWorst},
              {"full_after_drag_ms", afterDrag}, {"slider_preview_worst_ms", sliderWorst},
              {"full_after_slider_ms", afterSlider}, {"undo_full_ms", undo}};
  std::printf("%s\n", result.dump().c_str());
  return 0;
}
