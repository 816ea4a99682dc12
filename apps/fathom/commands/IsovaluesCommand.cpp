// fathom isovalues IN: iso-values read off the histogram of boundary voxels, at one or several
// detector scales, for the whole volume or per z-slab.
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <iostream>

#include "commands/CommandLine.h"
#include "commands/Commands.h"
#include "fathom/analysis/BoundaryIsovalues.h"
#include "fathom/analysis/HistogramPlot.h"
#include "fathom/analysis/IsovaluePersistence.h"
#include "fathom/core/Error.h"

namespace fathom::app {
namespace {

struct IsovaluesArgs {
  InputOptions input;
  std::vector<double> sigmas{1.0};
  std::optional<double> gradientThreshold;
  std::optional<double> gradientQuantile;
  double smooth = 2;
  int bins = 256;
  int peaks = 8;
  std::string method = "subvoxel";
  bool json = false;
  std::string plot;
  int perSlab = 0;
  int channel = 0;
  bool force = false;
};

nlohmann::json scaleJson(const ScaleIsovalues& scale) {
  nlohmann::json peaks = nlohmann::json::array();
  for (const Isovalue& peak : scale.peaks)
    peaks.push_back({{"value", peak.value}, {"prominence", peak.prominence}, {"count", peak.count},
                     {"low", peak.low}, {"high", peak.high}});
  return {{"sigma", scale.sigma},
          {"threshold", scale.threshold},
          {"threshold_rule", scale.thresholdRule},
          {"boundary_voxels", scale.boundaryVoxels},
          {"peaks", peaks}};
}

void printScale(const ScaleIsovalues& scale) {
  std::printf("sigma %g: gradient threshold %.4g (%s), %lld boundary voxels\n", scale.sigma, scale.threshold,
              scale.thresholdRule.c_str(), (long long)scale.boundaryVoxels);
  if (scale.peaks.empty()) {
    std::printf("  no peaks\n");
    return;
  }
  std::printf("  %4s  %10s  %10s  %9s  %21s\n", "rank", "iso-value", "prominence", "voxels", "interval (half height)");
  for (size_t rank = 0; rank < scale.peaks.size(); ++rank) {
    const Isovalue& peak = scale.peaks[rank];
    std::printf("  %4zu  %10.4g  %10.4g  %9lld  [%9.4g, %9.4g]\n", rank + 1, peak.value, peak.prominence,
                (long long)peak.count, peak.low, peak.high);
  }
}

int runIsovalues(const IsovaluesArgs& args) {
  Volume volume = args.input.read();
  IsovalueOptions options;
  options.gradientThreshold = args.gradientThreshold;
  options.gradientQuantile = args.gradientQuantile;
  options.smoothBins = args.smooth;
  options.bins = args.bins;
  options.maxPeaks = args.peaks;
  options.method = boundaryMethodFromString(args.method);
  if (args.channel < 0 || args.channel >= volume.channelCount())
    throw ParameterError(args.input.path + ": --channel " + std::to_string(args.channel) +
                         " does not exist (the volume has " + std::to_string(volume.channelCount()) + ")");

  std::vector<ScaleIsovalues> scales = findIsovaluesMultiscale(volume, args.channel, args.sigmas, options);
  std::span<const float> original = volume.channel(args.channel);
  auto [minimum, maximum] = std::minmax_element(original.begin(), original.end());
  const double valueRange = original.empty() ? 1.0 : double(*maximum - *minimum);
  std::vector<PersistentIsovalue> persistent = persistentIsovalues(scales, 0.05 * valueRange);

  // Per slab: the first scale's detector, the threshold chosen again inside each slab.
  struct Slab {
    int64_t z0, z1;
    ScaleIsovalues result;
  };
  std::vector<Slab> slabs;
  if (args.perSlab > 0) {
    const int64_t depth = volume.dims().z;
    const int64_t count = std::min<int64_t>(args.perSlab, depth);
    BoundaryField field = detectBoundaries(volume, args.channel, args.sigmas.front());
    Histogram range = histogramRange(original, args.bins);
    for (int64_t slab = 0; slab < count; ++slab) {
      int64_t z0 = slab * depth / count, z1 = (slab + 1) * depth / count;
      IsovalueOptions slabOptions = options;
      slabOptions.sigma = args.sigmas.front();
      slabOptions.region = Box{{0, 0, z0}, {volume.dims().x, volume.dims().y, z1}};
      slabs.push_back({z0, z1, isovaluesFromField(field, original, range, slabOptions)});
    }
  }
  // The top iso-value drifting by more than a typical half-width across slabs: no single
  // iso-value fits, the gradient-threshold (boundary) mode is the one to use.
  bool drifts = false;
  if (slabs.size() > 1) {
    double lowest = INFINITY, highest = -INFINITY, width = 0;
    int counted = 0;
    for (const Slab& slab : slabs)
      if (!slab.result.peaks.empty()) {
        const Isovalue& top = slab.result.peaks.front();
        lowest = std::min(lowest, top.value);
        highest = std::max(highest, top.value);
        width += top.high - top.low;
        ++counted;
      }
    drifts = counted > 1 && highest - lowest > width / counted;
  }

  if (!args.plot.empty()) {
    HistogramPlot plot = boundaryHistogramPlot(scales.front(), std::filesystem::path(args.input.path).filename().string());
    writePlot(plot, args.plot, args.force);
  }

  if (args.json) {
    nlohmann::json output;
    output["scales"] = nlohmann::json::array();
    for (const ScaleIsovalues& scale : scales) output["scales"].push_back(scaleJson(scale));
    output["method"] = args.method;
    if (scales.size() > 1) {
      output["persistent"] = nlohmann::json::array();
      for (const PersistentIsovalue& group : persistent) {
        nlohmann::json ranks = nlohmann::json::array();
        for (const auto& rank : group.rank) ranks.push_back(rank ? nlohmann::json(*rank + 1) : nlohmann::json());
        output["persistent"].push_back({{"value", group.value}, {"scales", group.scales}, {"ranks", ranks}});
      }
    }
    if (!slabs.empty()) {
      output["slabs"] = nlohmann::json::array();
      for (const Slab& slab : slabs) {
        nlohmann::json entry = scaleJson(slab.result);
        entry["z"] = {slab.z0, slab.z1};
        output["slabs"].push_back(entry);
      }
      output["drifts_with_depth"] = drifts;
    }
    std::cout << output.dump(2) << "\n";
    return 0;
  }

  std::printf("%s, channel %d, method %s\n", args.input.path.c_str(), args.channel, args.method.c_str());
  for (const ScaleIsovalues& scale : scales) printScale(scale);
  if (scales.size() > 1) {
    std::printf("\nmultiscale: iso-values and their rank at each sigma (- = absent)\n  %10s", "iso-value");
    for (const ScaleIsovalues& scale : scales) std::printf("  %7s", ("s=" + std::to_string(scale.sigma).substr(0, 4)).c_str());
    std::printf("  persists\n");
    for (const PersistentIsovalue& group : persistent) {
      std::printf("  %10.4g", group.value);
      for (const auto& rank : group.rank)
        if (rank) std::printf("  %7d", *rank + 1);
        else std::printf("  %7s", "-");
      std::printf("  %d/%zu\n", group.scales, scales.size());
    }
  }
  if (!slabs.empty()) {
    std::printf("\nper slab (sigma %g): top iso-values\n", args.sigmas.front());
    for (const Slab& slab : slabs) {
      std::printf("  z %4lld..%-4lld threshold %-8.4g", (long long)slab.z0, (long long)slab.z1 - 1, slab.result.threshold);
      for (size_t rank = 0; rank < std::min<size_t>(3, slab.result.peaks.size()); ++rank)
        std::printf("  %.4g", slab.result.peaks[rank].value);
      std::printf("\n");
    }
    if (drifts)
      std::printf("the iso-value drifts with depth: no single iso-value fits the whole stack; render with "
                  "--mode boundary (a gradient threshold, e.g. %.4g) instead of an iso-value\n",
                  scales.front().threshold);
  }
  return 0;
}

}  // namespace

void addIsovaluesCommand(CLI::App& app, Action& action) {
  auto args = std::make_shared<IsovaluesArgs>();
  CLI::App* command = app.add_subcommand("isovalues", "iso-values from the histogram of boundary voxels (paper 3.3)");
  args->input.add(*command);
  command->add_option("--sigma", args->sigmas, "detector scale(s) in voxels, e.g. 1 or 0.7,1.5,3 (default 1)")
      ->delimiter(',');
  auto* threshold = command->add_option("--gradient-threshold", args->gradientThreshold,
                                        "keep voxels whose gradient magnitude exceeds G (intensity per voxel)");
  auto* quantile = command->add_option("--gradient-quantile", args->gradientQuantile,
                                       "keep voxels above this quantile of the gradient magnitudes (0..1)");
  threshold->excludes(quantile);
  command->add_option("--smooth", args->smooth, "Gaussian sigma over the histogram bins (default 2)")
      ->check(CLI::NonNegativeNumber);
  command->add_option("--bins", args->bins, "histogram bins (default 256)")->check(CLI::Range(2, 1 << 20));
  command->add_option("--peaks", args->peaks, "report at most this many peaks (default 8)")->check(CLI::PositiveNumber);
  command->add_option("--method", args->method, "plain | nms | subvoxel (default: subvoxel)")
      ->check(CLI::IsMember({"plain", "nms", "subvoxel"}));
  command->add_flag("--json", args->json, "print one JSON object");
  command->add_option("--plot", args->plot, "write the boundary histogram of the first scale (.png or .svg)");
  command->add_option("--per-slab", args->perSlab, "also analyze N z-slabs separately (photobleaching)")
      ->check(CLI::NonNegativeNumber);
  command->add_option("--channel", args->channel, "channel to analyze (default 0)");
  command->add_flag("--force", args->force, "replace an existing plot file");
  command->callback([args, &action] { action = [args] { return runIsovalues(*args); }; });
}

}  // namespace fathom::app
