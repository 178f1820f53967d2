#pragma once
// A log-log line plot as standalone SVG text (no library): axes with decade ticks,
// grid lines, a legend, one polyline with markers per series.

#include <string>
#include <utility>
#include <vector>

namespace penumbra {

struct PlotSeries {
  std::string name;
  std::string color;                              // CSS colour, e.g. "#1f77b4"
  std::vector<std::pair<double, double>> points;  // (x, y), both > 0; others are dropped
  bool dashed = false;
};

struct LogLogPlot {
  std::string title, xLabel, yLabel;
  std::vector<PlotSeries> series;
  int width = 760, height = 480;
};

std::string LogLogPlotSvg(const LogLogPlot& plot);

// Ticks of a log axis over [lo, hi] (lo < hi, both > 0): the powers of ten inside it, and
// also 2 and 5 times them when the range spans fewer than 2.5 decades.
std::vector<double> LogTicks(double lo, double hi);

}  // namespace penumbra
