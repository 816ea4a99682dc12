// How soon the first picture comes after a parameter change (a fixed workload, not Google
// Benchmark's loop). The chain median 3^3 -> gaussian -> laplacian_sharpen on the render
// benchmark's 256^3 volume, rendered 512x512 in dvr with shading: once with bench_render's
// translucent table, once with opaque surfaces. For each evaluation mode a session renders once (cold), then the gaussian's sigma
// changes (1.5 -> 1.8: the median stays cached, gaussian and sharpen must be recomputed) and the
// time to the next image is measured. Then it changes again (-> 2.1) and an interactive view's
// sequence is timed: first the preview, the chain on the coarser level (Session::previewField)
// rendered at half the image size, then the full image; then seven more changes with a preview
// each, as while a slider is dragged (their median). "reconstruct" is reconstruct-then-render:
// the whole chain's output, then the render. Usage: bench_first_image [--threads T] [--repeat R] [--mode M]
// (M: one evaluation mode only, for profiling); prints text and one JSON line; times are medians
// over R sessions.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "BenchVolume.h"
#include "fathom/core/Parallel.h"
#include "fathom/pipeline/Chain.h"
#include "fathom/pipeline/Session.h"
#include "fathom/render/VolumeRenderer.h"

using namespace fathom;
using Clock = std::chrono::steady_clock;

namespace {

double secondsSince(Clock::time_point start) { return std::chrono::duration<double>(Clock::now() - start).count(); }

double median(std::vector<double> values) {
  std::sort(values.begin(), values.end());
  return values[values.size() / 2];
}

struct Timings {
  double cold = 0, edit = 0;
  double preview = 0, refined = 0;  // the coarse level's image, then the full one (both from the edit)
  double dragPreview = 0;           // median preview while the slider moves on
  double editTouched = 0;  // fraction of the volume the edited image's rays touched
};

// The render benchmark's translucent table, and opaque surfaces (the shell stops every ray that
// meets it, as a CT skull does).
const std::vector<std::array<double, 2>> kTranslucent{{0, 0}, {40, 0}, {255, 0.3}};
const std::vector<std::array<double, 2>> kOpaque{{0, 0}, {40, 0}, {120, 1}};

Timings measure(const std::shared_ptr<const Volume>& volume, EvaluationMode mode,
                const std::vector<std::array<double, 2>>& opacity) {
  Chain transferFunction;
  transferFunction.steps = {{"median", {{"size", 3.0}}}, {"gaussian", {{"sigma", 1.5}}},
                            {"laplacian_sharpen", {{"strength", 0.5}}}};
  SessionOptions options;
  options.mode = mode;
  Session session(volume, transferFunction, options);
  ColoringSettings coloring;
  coloring.colormap = "viridis";
  coloring.range = std::array<double, 2>{0, 255};
  coloring.opacityPoints = opacity;
  RenderSettings settings;
  settings.view.width = settings.view.height = 512;
  // One renderer for the session, as an interactive view keeps it: after each edit it starts over
  // on the session's new field and keeps its buffers.
  std::optional<VolumeRenderer> renderer, coarseRenderer;
  auto image = [&](RenderStats* stats) {
    if (!renderer) renderer.emplace(std::vector<RenderChannel>{{session.field(0), coloring, std::nullopt}});
    else renderer->replaceField(0, session.field(0));
    return renderer->render(settings, stats);
  };
  // The coarse level has half the voxels along each axis, so an image of half the width and height
  // shows all of them.
  auto preview = [&](RenderStats* stats = nullptr) {
    auto fieldStart = Clock::now();
    auto field = session.previewField(0);
    if (std::getenv("FATHOM_BENCH_VERBOSE")) std::printf("preview field %.3f s\n", secondsSince(fieldStart));
    if (!coarseRenderer) coarseRenderer.emplace(std::vector<RenderChannel>{{field, coloring, std::nullopt}}, session.previewFactor());
    else coarseRenderer->replaceField(0, field);
    return coarseRenderer->renderPreview(settings, 2, stats);
  };
  Timings timings;
  auto start = Clock::now();
  preview();
  image(nullptr);
  timings.cold = secondsSince(start);

  session.setStepParameter(1, "sigma", 1.8);
  start = Clock::now();
  RenderStats stats;
  image(&stats);
  timings.edit = secondsSince(start);
  timings.editTouched = double(stats.touchedVoxels) / double(stats.totalVoxels);
  if (std::getenv("FATHOM_BENCH_VERBOSE"))
    std::printf("after the edit: prepare %.3f s, trace %.3f s\n%s\n", stats.prepareSeconds, stats.traceSeconds,
                toJson(session.stats()).dump().c_str());

  session.setStepParameter(1, "sigma", 2.1);
  start = Clock::now();
  RenderStats previewStats;
  preview(&previewStats);
  timings.preview = secondsSince(start);
  if (std::getenv("FATHOM_BENCH_VERBOSE"))
    std::printf("preview: prepare %.3f s, trace %.3f s\n", previewStats.prepareSeconds, previewStats.traceSeconds);
  image(nullptr);
  timings.refined = secondsSince(start);
  // A slider dragged on: previews only, one per step of the slider.
  std::vector<double> drag;
  for (int move = 1; move <= 7; ++move) {
    session.setStepParameter(1, "sigma", 2.1 + 0.1 * move);
    start = Clock::now();
    preview();
    drag.push_back(secondsSince(start));
  }
  timings.dragPreview = median(drag);
  return timings;
}

}  // namespace

int main(int argc, char** argv) {
  std::optional<ThreadLimit> limit;
  int repeat = 3;
  std::string only;
  for (int index = 1; index + 1 < argc; index += 2) {
    if (std::strcmp(argv[index], "--threads") == 0) limit.emplace(std::atoi(argv[index + 1]));
    else if (std::strcmp(argv[index], "--repeat") == 0) repeat = std::max(1, std::atoi(argv[index + 1]));
    else if (std::strcmp(argv[index], "--mode") == 0) only = argv[index + 1];
  }
  Grid grid;
  grid.dims = {bench::kVolumeSize, bench::kVolumeSize, bench::kVolumeSize};
  auto volume = std::make_shared<Volume>(grid, 1, VoxelType::U8);
  auto values = bench::makeBenchVolume();
  std::copy(values->begin(), values->end(), volume->channel(0).begin());

  nlohmann::json results;
  const std::pair<const char*, EvaluationMode> modes[] = {{"reconstruct", EvaluationMode::Reconstruct},
                                                          {"integrated", EvaluationMode::Integrated},
                                                          {"hybrid", EvaluationMode::Hybrid}};
  std::printf("threads %d, 256^3, median 3 -> gaussian -> laplacian_sharpen, 512x512 dvr, medians of %d sessions\n",
              threadCount(), repeat);
  for (const auto& [table, opacity] : {std::pair{"translucent", &kTranslucent}, std::pair{"opaque", &kOpaque}}) {
    std::printf("%s (opacity points", table);
    for (const auto& point : *opacity) std::printf(" %g:%g", point[0], point[1]);
    std::printf(")\n%-12s %10s %12s %11s %16s %16s %10s\n", "mode", "cold s", "after edit s", "preview s",
                "then full image s", "preview (drag) s", "touched");
    nlohmann::json& rows = results[table];
    for (const auto& [name, mode] : modes) {
      if (!only.empty() && only != name) continue;
      std::vector<double> cold, edit, preview, refined, drag, touched;
      for (int run = 0; run < repeat; ++run) {
        Timings timings = measure(volume, mode, *opacity);
        cold.push_back(timings.cold), edit.push_back(timings.edit), preview.push_back(timings.preview);
        refined.push_back(timings.refined), drag.push_back(timings.dragPreview), touched.push_back(timings.editTouched);
      }
      rows[name] = {{"cold_s", median(cold)},       {"edit_s", median(edit)},      {"preview_s", median(preview)},
                    {"refined_s", median(refined)}, {"drag_preview_s", median(drag)}, {"touched", median(touched)}};
      std::printf("%-12s %10.3f %12.3f %11.3f %16.3f %16.3f %9.0f%%\n", name, median(cold), median(edit), median(preview),
                  median(refined), median(drag), 100 * median(touched));
    }
    if (!only.empty()) continue;
    double baseline = rows["reconstruct"]["edit_s"];
    rows["ratio_edit"] = baseline / double(rows["integrated"]["edit_s"]);
    rows["ratio_preview"] = baseline / double(rows["integrated"]["preview_s"]);
    rows["ratio_drag_preview"] = baseline / double(rows["integrated"]["drag_preview_s"]);
    std::printf("reconstruct-then-render / integrated: full image after the edit %.2fx; first image (the preview) %.2fx, "
                "%.2fx while the slider moves on\n",
                double(rows["ratio_edit"]), double(rows["ratio_preview"]), double(rows["ratio_drag_preview"]));
  }
  std::printf("%s\n", results.dump().c_str());
}
