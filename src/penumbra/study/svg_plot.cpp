#include "penumbra/study/svg_plot.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <sstream>

#include "penumbra/util/markup.h"

namespace penumbra {

namespace {

std::string Escape(const std::string& text) { return EscapeMarkup(text); }

std::string TickLabel(double v) {
  char text[32];
  if (v >= 1e-3 && v < 1e5) std::snprintf(text, sizeof text, "%g", v);
  else std::snprintf(text, sizeof text, "%.0e", v);
  return text;
}

}  // namespace

std::vector<double> LogTicks(double lo, double hi) {
  std::vector<double> ticks;
  const int first = int(std::floor(std::log10(lo))), last = int(std::ceil(std::log10(hi)));
  const bool fine = std::log10(hi / lo) < 2.5;  // few decades: label 2 and 5 too
  for (int e = first; e <= last; ++e) {
    for (double m : {1.0, 2.0, 5.0}) {
      if (m != 1.0 && !fine) continue;
      const double v = m * std::pow(10.0, e);
      if (v >= lo * (1 - 1e-9) && v <= hi * (1 + 1e-9)) ticks.push_back(v);
    }
  }
  return ticks;
}

std::string LogLogPlotSvg(const LogLogPlot& plot) {
  // Find the data range, padded by a tenth of a decade on each side.
  double xmin = std::numeric_limits<double>::max(), xmax = 0, ymin = xmin, ymax = 0;
  for (const PlotSeries& s : plot.series)
    for (auto [x, y] : s.points) {
      if (!(x > 0 && y > 0 && std::isfinite(x) && std::isfinite(y))) continue;
      xmin = std::min(xmin, x), xmax = std::max(xmax, x), ymin = std::min(ymin, y), ymax = std::max(ymax, y);
    }
  if (xmax == 0) xmin = 1, xmax = 10, ymin = 1, ymax = 10;
  auto pad = [](double& lo, double& hi) {
    double a = std::log10(lo), b = std::log10(hi);
    if (b - a < 1) {  // at least one decade shown
      const double mid = 0.5 * (a + b);
      a = mid - 0.5, b = mid + 0.5;
    }
    const double margin = 0.08 * (b - a);
    lo = std::pow(10.0, a - margin), hi = std::pow(10.0, b + margin);
  };
  pad(xmin, xmax);
  pad(ymin, ymax);

  // Lay out the plot area, leaving room for tick labels and the legend on the right.
  const double left = 78, right = 210, top = 40, bottom = 58;
  const double w = plot.width - left - right, h = plot.height - top - bottom;
  auto px = [&](double x) {
    return left + w * (std::log10(x) - std::log10(xmin)) / (std::log10(xmax) - std::log10(xmin));
  };
  auto py = [&](double y) {
    return top + h * (1 - (std::log10(y) - std::log10(ymin)) / (std::log10(ymax) - std::log10(ymin)));
  };

  std::ostringstream svg;
  svg.precision(6);
  svg << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << plot.width << "\" height=\"" << plot.height
      << "\" viewBox=\"0 0 " << plot.width << ' ' << plot.height << "\" font-family=\"sans-serif\" font-size=\"12\">\n";
  svg << "<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n";
  svg << "<text x=\"" << left + w / 2 << "\" y=\"22\" text-anchor=\"middle\" font-size=\"15\">" << Escape(plot.title)
      << "</text>\n";

  // Draw the grid, the ticks and their labels.
  for (double x : LogTicks(xmin, xmax)) {
    svg << "<line x1=\"" << px(x) << "\" y1=\"" << top << "\" x2=\"" << px(x) << "\" y2=\"" << top + h
        << "\" stroke=\"#ddd\"/>\n";
    svg << "<line x1=\"" << px(x) << "\" y1=\"" << top + h << "\" x2=\"" << px(x) << "\" y2=\"" << top + h + 5
        << "\" stroke=\"black\"/>\n";
    svg << "<text x=\"" << px(x) << "\" y=\"" << top + h + 19 << "\" text-anchor=\"middle\">" << TickLabel(x)
        << "</text>\n";
  }
  for (double y : LogTicks(ymin, ymax)) {
    svg << "<line x1=\"" << left << "\" y1=\"" << py(y) << "\" x2=\"" << left + w << "\" y2=\"" << py(y)
        << "\" stroke=\"#ddd\"/>\n";
    svg << "<line x1=\"" << left - 5 << "\" y1=\"" << py(y) << "\" x2=\"" << left << "\" y2=\"" << py(y)
        << "\" stroke=\"black\"/>\n";
    svg << "<text x=\"" << left - 8 << "\" y=\"" << py(y) + 4 << "\" text-anchor=\"end\">" << TickLabel(y)
        << "</text>\n";
  }
  svg << "<rect x=\"" << left << "\" y=\"" << top << "\" width=\"" << w << "\" height=\"" << h
      << "\" fill=\"none\" stroke=\"black\"/>\n";
  svg << "<text x=\"" << left + w / 2 << "\" y=\"" << plot.height - 14 << "\" text-anchor=\"middle\">"
      << Escape(plot.xLabel) << "</text>\n";
  svg << "<text transform=\"translate(18," << top + h / 2 << ") rotate(-90)\" text-anchor=\"middle\">"
      << Escape(plot.yLabel) << "</text>\n";

  // Draw each series: a polyline through its points in x order, a marker at each.
  int row = 0;
  for (const PlotSeries& s : plot.series) {
    std::vector<std::pair<double, double>> points;
    for (auto p : s.points)
      if (p.first > 0 && p.second > 0 && std::isfinite(p.first) && std::isfinite(p.second)) points.push_back(p);
    std::sort(points.begin(), points.end());
    const std::string dash = s.dashed ? " stroke-dasharray=\"6,4\"" : "";
    if (points.size() > 1) {
      svg << "<polyline fill=\"none\" stroke=\"" << s.color << "\" stroke-width=\"2\"" << dash << " points=\"";
      for (auto [x, y] : points) svg << px(x) << ',' << py(y) << ' ';
      svg << "\"/>\n";
    }
    for (auto [x, y] : points)
      svg << "<circle cx=\"" << px(x) << "\" cy=\"" << py(y) << "\" r=\"3.5\" fill=\"" << s.color << "\"/>\n";
    const double ly = top + 8 + 20 * row++, lx = left + w + 16;
    svg << "<line x1=\"" << lx << "\" y1=\"" << ly << "\" x2=\"" << lx + 24 << "\" y2=\"" << ly << "\" stroke=\""
        << s.color << "\" stroke-width=\"2\"" << dash << "/>\n";
    svg << "<circle cx=\"" << lx + 12 << "\" cy=\"" << ly << "\" r=\"3.5\" fill=\"" << s.color << "\"/>\n";
    svg << "<text x=\"" << lx + 32 << "\" y=\"" << ly + 4 << "\">" << Escape(s.name) << "</text>\n";
  }
  svg << "</svg>\n";
  return svg.str();
}

}  // namespace penumbra
