#include "fathom/analysis/HistogramPlot.h"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>

#include "fathom/image/BitmapFont.h"
#include "fathom/core/Error.h"
#include "fathom/io/OutputFile.h"

namespace fathom {

std::vector<double> niceTicks(double low, double high, int count) {
  if (!(high > low) || count < 1) return {low};
  double raw = (high - low) / count;
  double magnitude = std::pow(10.0, std::floor(std::log10(raw)));
  double residual = raw / magnitude;
  double step = (residual < 1.5 ? 1 : residual < 3 ? 2 : residual < 7 ? 5 : 10) * magnitude;
  std::vector<double> ticks;
  for (double tick = std::ceil(low / step - 1e-9) * step; tick <= high + 1e-9 * step; tick += step)
    ticks.push_back(std::abs(tick) < 1e-12 * step ? 0.0 : tick);
  return ticks;
}

std::string formatTick(double value, double step) {
  char text[32];
  if (std::abs(value) >= 1e6 || (std::abs(value) > 0 && std::abs(value) < 1e-3)) {
    std::snprintf(text, sizeof text, "%.2g", value);
  } else {
    int decimals = step >= 1 ? 0 : int(std::ceil(-std::log10(step) - 1e-9));
    std::snprintf(text, sizeof text, "%.*f", decimals, value);
  }
  return text;
}

namespace {

// The plot's geometry, shared by PNG and SVG so both look alike.
struct Frame {
  double left = 78, right = 20, top = 40, bottom = 58;
  double width, height;  // of the whole picture
  double xLow, xHigh, yHigh;
  bool logCounts;
  double plotWidth() const { return width - left - right; }
  double plotHeight() const { return height - top - bottom; }
  double x(double value) const { return left + (value - xLow) / (xHigh - xLow) * plotWidth(); }
  double y(double count) const {
    double scaled = logCounts ? std::log10(1 + std::max(0.0, count)) : count;
    double top_ = logCounts ? std::log10(1 + yHigh) : yHigh;
    return top + plotHeight() * (1 - scaled / (top_ > 0 ? top_ : 1));
  }
};

Frame frameOf(const HistogramPlot& plot) {
  Frame frame;
  frame.width = plot.width;
  frame.height = plot.height;
  frame.xLow = plot.bars.low;
  frame.xHigh = plot.bars.high > plot.bars.low ? plot.bars.high : plot.bars.low + 1;
  double highest = 0;
  for (double count : plot.bars.counts) highest = std::max(highest, count);
  if (plot.line)
    for (double count : plot.line->counts) highest = std::max(highest, count);
  frame.yHigh = highest > 0 ? highest * 1.08 : 1;
  frame.logCounts = plot.logCounts;
  return frame;
}

// Y ticks: nice numbers on a linear axis, powers of ten on a log axis.
std::vector<double> yTicks(const Frame& frame) {
  if (!frame.logCounts) return niceTicks(0, frame.yHigh, 5);
  std::vector<double> ticks{0};
  for (double power = 1; power <= frame.yHigh; power *= 10) ticks.push_back(power);
  return ticks;
}

std::string yLabelOf(double tick, const Frame& frame, const std::vector<double>& ticks) {
  if (frame.logCounts) {
    char text[16];
    if (tick < 1e4) std::snprintf(text, sizeof text, "%g", tick);
    else std::snprintf(text, sizeof text, "1e%d", int(std::lround(std::log10(tick))));
    return text;
  }
  return formatTick(tick, ticks.size() > 1 ? ticks[1] - ticks[0] : 1);
}

constexpr uint32_t kBackground = 0xffffffff, kAxis = 0x202020ff, kGrid = 0xe4e4e4ff, kBar = 0x6f9fd8ff,
                   kLine = 0xd0402aff, kMarker = 0x1b7a3aff, kInterval = 0xdcefe0ff;

void fillRect(Image& image, int x0, int y0, int x1, int y1, uint32_t rgba) {
  x0 = std::max(0, x0);
  y0 = std::max(0, y0);
  x1 = std::min(image.width, x1);
  y1 = std::min(image.height, y1);
  for (int y = y0; y < y1; ++y)
    for (int x = x0; x < x1; ++x) {
      uint8_t* pixel = image.pixel(x, y);
      pixel[0] = uint8_t(rgba >> 24);
      pixel[1] = uint8_t(rgba >> 16);
      pixel[2] = uint8_t(rgba >> 8);
      pixel[3] = uint8_t(rgba);
    }
}

// A line two pixels thick, sampled densely (plots are small, speed is irrelevant).
void drawLine(Image& image, double x0, double y0, double x1, double y1, uint32_t rgba, int thickness = 2) {
  int steps = int(std::max(std::abs(x1 - x0), std::abs(y1 - y0))) * 2 + 1;
  for (int step = 0; step <= steps; ++step) {
    double t = double(step) / steps;
    int x = int(std::lround(x0 + t * (x1 - x0))), y = int(std::lround(y0 + t * (y1 - y0)));
    fillRect(image, x - thickness / 2, y - thickness / 2, x - thickness / 2 + thickness, y - thickness / 2 + thickness, rgba);
  }
}

std::string escapeXml(const std::string& text) {
  std::string result;
  for (char character : text) {
    switch (character) {
      case '<': result += "&lt;"; break;
      case '>': result += "&gt;"; break;
      case '&': result += "&amp;"; break;
      case '"': result += "&quot;"; break;
      default: result += character;
    }
  }
  return result;
}

std::string markerText(const PlotMarker& marker) { return marker.label; }

}  // namespace

Image renderPlotPng(const HistogramPlot& plot) {
  Frame frame = frameOf(plot);
  Image image(plot.width, plot.height, kBackground);
  const int plotLeft = int(frame.left), plotTop = int(frame.top);
  const int plotRight = int(frame.left + frame.plotWidth()), plotBottom = int(frame.top + frame.plotHeight());
  const int scale = 2;  // font pixels are 2x2: 10x14 glyphs, legible at 100%

  std::vector<double> ticksY = yTicks(frame);
  for (double tick : ticksY) {
    int y = int(std::lround(frame.y(tick)));
    fillRect(image, plotLeft, y, plotRight, y + 1, kGrid);
    std::string label = yLabelOf(tick, frame, ticksY);
    drawText(image, plotLeft - 8 - textWidth(label, 1) * 1, y - 3, label, kAxis, 1);
  }
  for (const PlotMarker& marker : plot.markers)
    if (marker.interval) {
      int x0 = int(std::lround(frame.x((*marker.interval)[0]))), x1 = int(std::lround(frame.x((*marker.interval)[1])));
      fillRect(image, std::max(x0, plotLeft), plotTop, std::min(std::max(x1, x0 + 1), plotRight), plotBottom, kInterval);
    }
  const Histogram& bars = plot.bars;
  for (int bin = 0; bin < bars.binCount(); ++bin) {
    double x0 = frame.x(bars.valueAt(bin)), x1 = frame.x(bars.valueAt(bin + 1));
    int left = int(std::floor(x0)), right = std::max(left + 1, int(std::floor(x1)));
    fillRect(image, left, int(std::lround(frame.y(bars.counts[size_t(bin)]))), right, plotBottom, kBar);
  }
  if (plot.line) {
    const Histogram& line = *plot.line;
    for (int bin = 1; bin < line.binCount(); ++bin)
      drawLine(image, frame.x(line.binCenter(bin - 1)), frame.y(line.counts[size_t(bin - 1)]), frame.x(line.binCenter(bin)),
               frame.y(line.counts[size_t(bin)]), kLine);
  }
  for (size_t index = 0; index < plot.markers.size(); ++index) {
    const PlotMarker& marker = plot.markers[index];
    int x = int(std::lround(frame.x(marker.value)));
    for (int y = plotTop; y < plotBottom; y += 6) fillRect(image, x, y, x + 1, std::min(y + 3, plotBottom), kMarker);
    std::string label = markerText(marker);
    int width = textWidth(label, 1);
    int labelX = std::clamp(x - width / 2, plotLeft + 2, plotRight - width - 2);
    int labelY = plotTop + 4 + int(index % 3) * 11;  // staggered so neighbors do not collide
    fillRect(image, labelX - 2, labelY - 2, labelX + width + 2, labelY + kGlyphHeight + 2, kBackground);
    drawText(image, labelX, labelY, label, kMarker, 1);
  }
  // Axes and x ticks.
  fillRect(image, plotLeft - 1, plotTop, plotLeft + 1, plotBottom + 1, kAxis);
  fillRect(image, plotLeft - 1, plotBottom, plotRight, plotBottom + 2, kAxis);
  std::vector<double> ticksX = niceTicks(frame.xLow, frame.xHigh, 8);
  double stepX = ticksX.size() > 1 ? ticksX[1] - ticksX[0] : 1;
  for (double tick : ticksX) {
    int x = int(std::lround(frame.x(tick)));
    fillRect(image, x, plotBottom + 2, x + 1, plotBottom + 7, kAxis);
    std::string label = formatTick(tick, stepX);
    drawText(image, x - textWidth(label, 1) / 2, plotBottom + 10, label, kAxis, 1);
  }
  drawText(image, plotLeft + int(frame.plotWidth()) / 2 - textWidth(plot.xLabel, scale) / 2, plot.height - 22,
           plot.xLabel, kAxis, scale);
  std::string yTitle = plot.yLabel + (plot.logCounts ? " (log)" : "");
  drawText(image, 10, plotTop + int(frame.plotHeight()) / 2 + textWidth(yTitle, scale) / 2, yTitle, kAxis, scale, true);
  // A long title (a path) drops to the small font rather than run off the picture.
  int titleScale = textWidth(plot.title, scale) <= plot.width - plotLeft - 10 ? scale : 1;
  drawText(image, plotLeft, titleScale == scale ? 12 : 16, plot.title, kAxis, titleScale);
  return image;
}

std::string renderPlotSvg(const HistogramPlot& plot) {
  Frame frame = frameOf(plot);
  const double plotBottom = frame.top + frame.plotHeight(), plotRight = frame.left + frame.plotWidth();
  std::ostringstream svg;
  svg.precision(6);
  svg << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << plot.width << "\" height=\"" << plot.height
      << "\" viewBox=\"0 0 " << plot.width << " " << plot.height << "\" font-family=\"sans-serif\">\n";
  svg << "<rect width=\"100%\" height=\"100%\" fill=\"#ffffff\"/>\n";
  std::vector<double> ticksY = yTicks(frame);
  for (double tick : ticksY) {
    double y = frame.y(tick);
    svg << "<line x1=\"" << frame.left << "\" x2=\"" << plotRight << "\" y1=\"" << y << "\" y2=\"" << y
        << "\" stroke=\"#e4e4e4\"/>\n";
    svg << "<text x=\"" << frame.left - 8 << "\" y=\"" << y + 4 << "\" font-size=\"12\" text-anchor=\"end\">"
        << escapeXml(yLabelOf(tick, frame, ticksY)) << "</text>\n";
  }
  for (const PlotMarker& marker : plot.markers)
    if (marker.interval) {
      double x0 = frame.x((*marker.interval)[0]), x1 = frame.x((*marker.interval)[1]);
      svg << "<rect x=\"" << x0 << "\" y=\"" << frame.top << "\" width=\"" << std::max(1.0, x1 - x0) << "\" height=\""
          << frame.plotHeight() << "\" fill=\"#dcefe0\"/>\n";
    }
  svg << "<g fill=\"#6f9fd8\">\n";
  const Histogram& bars = plot.bars;
  for (int bin = 0; bin < bars.binCount(); ++bin) {
    double x0 = frame.x(bars.valueAt(bin)), x1 = frame.x(bars.valueAt(bin + 1)), y = frame.y(bars.counts[size_t(bin)]);
    if (plotBottom - y <= 0) continue;
    svg << "<rect x=\"" << x0 << "\" y=\"" << y << "\" width=\"" << x1 - x0 << "\" height=\"" << plotBottom - y << "\"/>\n";
  }
  svg << "</g>\n";
  if (plot.line) {
    svg << "<polyline fill=\"none\" stroke=\"#d0402a\" stroke-width=\"2\" points=\"";
    for (int bin = 0; bin < plot.line->binCount(); ++bin)
      svg << frame.x(plot.line->binCenter(bin)) << "," << frame.y(plot.line->counts[size_t(bin)]) << " ";
    svg << "\"/>\n";
  }
  for (size_t index = 0; index < plot.markers.size(); ++index) {
    const PlotMarker& marker = plot.markers[index];
    double x = frame.x(marker.value);
    svg << "<line x1=\"" << x << "\" x2=\"" << x << "\" y1=\"" << frame.top << "\" y2=\"" << plotBottom
        << "\" stroke=\"#1b7a3a\" stroke-dasharray=\"3,3\"/>\n";
    svg << "<text x=\"" << x << "\" y=\"" << frame.top + 12 + double(index % 3) * 13
        << "\" font-size=\"12\" text-anchor=\"middle\" fill=\"#1b7a3a\">" << escapeXml(markerText(marker)) << "</text>\n";
  }
  svg << "<line x1=\"" << frame.left << "\" x2=\"" << frame.left << "\" y1=\"" << frame.top << "\" y2=\"" << plotBottom
      << "\" stroke=\"#202020\" stroke-width=\"2\"/>\n";
  svg << "<line x1=\"" << frame.left << "\" x2=\"" << plotRight << "\" y1=\"" << plotBottom << "\" y2=\"" << plotBottom
      << "\" stroke=\"#202020\" stroke-width=\"2\"/>\n";
  std::vector<double> ticksX = niceTicks(frame.xLow, frame.xHigh, 8);
  double stepX = ticksX.size() > 1 ? ticksX[1] - ticksX[0] : 1;
  for (double tick : ticksX) {
    double x = frame.x(tick);
    svg << "<line x1=\"" << x << "\" x2=\"" << x << "\" y1=\"" << plotBottom << "\" y2=\"" << plotBottom + 6
        << "\" stroke=\"#202020\"/>\n";
    svg << "<text x=\"" << x << "\" y=\"" << plotBottom + 20 << "\" font-size=\"12\" text-anchor=\"middle\">"
        << escapeXml(formatTick(tick, stepX)) << "</text>\n";
  }
  svg << "<text x=\"" << frame.left + frame.plotWidth() / 2 << "\" y=\"" << plot.height - 12
      << "\" font-size=\"15\" text-anchor=\"middle\">" << escapeXml(plot.xLabel) << "</text>\n";
  double middleY = frame.top + frame.plotHeight() / 2;
  svg << "<text x=\"20\" y=\"" << middleY << "\" font-size=\"15\" text-anchor=\"middle\" transform=\"rotate(-90 20 "
      << middleY << ")\">" << escapeXml(plot.yLabel + (plot.logCounts ? " (log scale)" : "")) << "</text>\n";
  svg << "<text x=\"" << frame.left << "\" y=\"24\" font-size=\"16\">" << escapeXml(plot.title) << "</text>\n";
  svg << "</svg>\n";
  return svg.str();
}

std::string histogramCsv(const HistogramPlot& plot) {
  std::ostringstream csv;
  csv.precision(10);
  csv << "bin_low,bin_high,center,count" << (plot.line ? ",smoothed" : "") << "\n";
  for (int bin = 0; bin < plot.bars.binCount(); ++bin) {
    csv << plot.bars.valueAt(bin) << "," << plot.bars.valueAt(bin + 1) << "," << plot.bars.binCenter(bin) << ","
        << plot.bars.counts[size_t(bin)];
    if (plot.line) csv << "," << plot.line->counts[size_t(bin)];
    csv << "\n";
  }
  return csv.str();
}

std::string histogramJson(const HistogramPlot& plot) {
  nlohmann::json json{{"low", plot.bars.low}, {"high", plot.bars.high}, {"bins", plot.bars.binCount()},
                      {"counts", plot.bars.counts}, {"outside", plot.bars.outside}};
  if (plot.line) json["smoothed"] = plot.line->counts;
  json["peaks"] = nlohmann::json::array();
  for (const PlotMarker& marker : plot.markers) {
    nlohmann::json peak{{"value", marker.value}, {"label", marker.label}};
    if (marker.interval) peak["interval"] = *marker.interval;
    json["peaks"].push_back(peak);
  }
  return json.dump(2) + "\n";
}

void writePlot(const HistogramPlot& plot, const std::filesystem::path& path, bool overwrite) {
  std::string extension = path.extension().string();
  std::transform(extension.begin(), extension.end(), extension.begin(), [](unsigned char c) { return std::tolower(c); });
  if (extension == ".png") {
    writePng(renderPlotPng(plot), path, overwrite);
    return;
  }
  std::string text;
  if (extension == ".svg") text = renderPlotSvg(plot);
  else if (extension == ".csv") text = histogramCsv(plot);
  else if (extension == ".json") text = histogramJson(plot);
  else throw ParameterError(path.string() + ": unknown plot format '" + extension + "' (use .png, .svg, .csv or .json)");
  writeAtomically(path, overwrite, [&](const std::filesystem::path& temporary) {
    writeFile(temporary, path, text);
  });
}

HistogramPlot boundaryHistogramPlot(const ScaleIsovalues& scale, const std::string& source) {
  HistogramPlot plot;
  char title[256];
  std::snprintf(title, sizeof title, "%s: boundary voxels, sigma %g, gradient > %.3g", source.c_str(), scale.sigma,
                scale.threshold);
  plot.title = title;
  plot.yLabel = "boundary voxels";
  plot.bars = scale.histogram;
  plot.line = scale.smoothedHistogram;
  for (size_t rank = 0; rank < scale.peaks.size(); ++rank) {
    const Isovalue& peak = scale.peaks[rank];
    char label[64];
    std::snprintf(label, sizeof label, "#%zu: %.4g", rank + 1, peak.value);
    plot.markers.push_back({peak.value, label, std::array<double, 2>{peak.low, peak.high}});
  }
  return plot;
}

}  // namespace fathom
