#pragma once
// Histogram plots a person can read: bars for the counts, an optional line (the smoothed
// histogram), linear or log counts, axes with "nice" ticks, tick labels and axis titles, and
// detected peaks marked with their values. PNG (rasterized here with the tiny bitmap font) and
// SVG (real <text>), plus the numbers as CSV or JSON.
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "fathom/analysis/BoundaryIsovalues.h"
#include "fathom/analysis/Histogram.h"
#include "fathom/image/Image.h"

namespace fathom {

struct PlotMarker {
  double value = 0;
  std::string label;
  std::optional<std::array<double, 2>> interval;  // shaded behind the bars
};

struct HistogramPlot {
  std::string title, xLabel = "intensity", yLabel = "voxels";
  Histogram bars;
  std::optional<Histogram> line;  // same bins as `bars`
  bool logCounts = false;
  std::vector<PlotMarker> markers;
  int width = 900, height = 520;
};

// About `count` round tick positions (1, 2 or 5 times a power of ten) covering [low, high].
std::vector<double> niceTicks(double low, double high, int count);
std::string formatTick(double value, double step);

Image renderPlotPng(const HistogramPlot& plot);
std::string renderPlotSvg(const HistogramPlot& plot);
std::string histogramCsv(const HistogramPlot& plot);   // bin_low,bin_high,center,count[,smoothed]
std::string histogramJson(const HistogramPlot& plot);  // {"low","high","bins","counts",["smoothed"],"peaks"}

// Chooses the format from the extension (.png, .svg, .csv, .json); IoError if the file exists and
// !overwrite; ParameterError for another extension.
void writePlot(const HistogramPlot& plot, const std::filesystem::path& path, bool overwrite);

// The boundary histogram of one scale with its smoothed curve and peaks (rank: value).
HistogramPlot boundaryHistogramPlot(const ScaleIsovalues& scale, const std::string& source);

}  // namespace fathom
