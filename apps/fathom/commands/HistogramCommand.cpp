// fathom histogram IN: the intensity histogram of one channel, or of the output of a chain of
// steps (--step/--tf), printed, plotted (PNG/SVG) or written as numbers (CSV/JSON), with its most
// prominent peaks marked.
#include <cstdio>
#include <iostream>

#include "commands/CommandLine.h"
#include "commands/Commands.h"
#include "fathom/analysis/HistogramPlot.h"
#include "fathom/analysis/PeakFinding.h"
#include "fathom/analysis/Smoothing.h"
#include "fathom/core/Error.h"
#include "fathom/document/TransferFunction.h"
#include "fathom/pipeline/Session.h"

namespace fathom::app {
namespace {

struct HistogramArgs {
  InputOptions input;
  int bins = 256;
  bool log = false;
  double smooth = 2;
  int peaks = 5;
  int channel = 0;
  std::vector<std::string> steps;
  std::string transferFunction;
  std::string output;
  bool force = false;
};

int runHistogram(const HistogramArgs& args) {
  auto loaded = std::make_shared<const Volume>(args.input.read());
  const Volume& volume = *loaded;
  if (args.channel < 0 || args.channel >= volume.channelCount())
    throw ParameterError(args.input.path + ": --channel " + std::to_string(args.channel) +
                         " does not exist (the volume has " + std::to_string(volume.channelCount()) + ")");
  std::span<const float> values = volume.channel(args.channel);
  // Through the chain when one is given: the histogram of the last step's output.
  std::shared_ptr<const std::vector<float>> processed;
  const bool chained = !args.steps.empty() || !args.transferFunction.empty();
  if (chained) {
    TransferFunction tf;
    if (!args.transferFunction.empty()) tf = readTransferFunction(args.transferFunction);
    for (const auto& text : args.steps) tf.steps.push_back(parseStepArgument(text));
    SessionOptions options;
    options.mode = EvaluationMode::Reconstruct;
    options.expectedFraction = 1.0;
    Session session(loaded, tf.chain(), options);
    processed = session.evaluation(args.channel)->evaluateVolume();
    values = *processed;
  }
  Histogram histogram =
      computeHistogram(values, {.bins = args.bins, .integerValues = !chained && holdsWholeNumbers(values)});
  Histogram smooth = smoothed(histogram, args.smooth);
  // Peaks on the log scale when asked: there a tissue mode next to a huge background stands out.
  std::vector<Peak> peaks = findPeaks(args.log ? logScaled(smooth).counts : smooth.counts, 0.01);
  if (int(peaks.size()) > args.peaks) peaks.resize(size_t(args.peaks));

  HistogramPlot plot;
  plot.title = std::filesystem::path(args.input.path).filename().string() + (volume.channelCount() > 1 ? ", channel " + std::to_string(args.channel) : "");
  if (chained) plot.title += " after " + std::to_string(args.steps.size()) + " step(s)" +
                             (args.transferFunction.empty() ? "" : " + " + args.transferFunction);
  plot.bars = histogram;
  plot.line = smooth;
  plot.logCounts = args.log;
  for (size_t rank = 0; rank < peaks.size(); ++rank) {
    char label[64];
    double value = histogram.binCenter(peaks[rank].index);
    std::snprintf(label, sizeof label, "#%zu: %.4g", rank + 1, value);
    plot.markers.push_back({value, label, std::nullopt});
  }
  if (!args.output.empty()) {
    writePlot(plot, args.output, args.force);
    return 0;
  }
  std::printf("%s: %d bins over [%g, %g], width %g, %.0f voxels\n", args.input.path.c_str(), histogram.binCount(),
              histogram.low, histogram.high, histogram.binWidth(), histogram.total());
  std::printf("peaks (smoothed over %g bins%s):\n", args.smooth, args.log ? ", log counts" : "");
  for (size_t rank = 0; rank < peaks.size(); ++rank)
    std::printf("  %zu  %10.4g  count %10.0f  prominence %.4g\n", rank + 1, histogram.binCenter(peaks[rank].index),
                histogram.counts[size_t(peaks[rank].index)], peaks[rank].prominence);
  return 0;
}

}  // namespace

void addHistogramCommand(CLI::App& app, Action& action) {
  auto args = std::make_shared<HistogramArgs>();
  CLI::App* command = app.add_subcommand("histogram", "intensity histogram: printed, plotted (.png/.svg) or as .csv/.json");
  args->input.add(*command);
  command->add_option("--bins", args->bins, "number of bins (default 256; whole-number data: whole values per bin)")
      ->check(CLI::Range(1, 1 << 20));
  command->add_flag("--log", args->log, "log counts (plot and peak finding)");
  command->add_option("--smooth", args->smooth, "Gaussian sigma over bins for the curve and peaks (default 2)")
      ->check(CLI::NonNegativeNumber);
  command->add_option("--peaks", args->peaks, "mark at most this many peaks (default 5)")->check(CLI::NonNegativeNumber);
  command->add_option("--channel", args->channel, "channel (default 0)");
  command->add_option("--step", args->steps, "a processing step before histogramming, e.g. gaussian:sigma=1.5 (repeatable)");
  command->add_option("--tf", args->transferFunction, "transfer-function document whose steps run first");
  command->add_option("-o,--output", args->output, "write OUT.png, .svg, .csv or .json instead of printing");
  command->add_flag("--force", args->force, "replace an existing output file");
  command->callback([args, &action] { action = [args] { return runHistogram(*args); }; });
}

}  // namespace fathom::app
