// Offscreen PNG charts with VTK's chart classes (vtkChartXY in a vtkContextView, offscreen render
// window, vtkPNGWriter). Used by benchmarks to draw their result plots; needs an X display (tests
// and scripts run under xvfb-run).
#pragma once

#include <string>
#include <vector>

#include "trocar/result.h"

namespace trocar::viewer {

struct PlotSeries {
  std::string name;        // legend entry
  std::vector<double> x, y;
  bool line = false;       // false: markers only; true: a polyline through the points (in order)
  double width = 2.0;      // line width or marker size scale
};

struct Plot {
  std::string title, x_label, y_label;
  bool log_x = false, log_y = false;
  std::vector<PlotSeries> series;
  /// Vertical reference lines (e.g. a 1 ms budget) drawn as dashed black lines with a legend entry.
  std::vector<std::pair<double, std::string>> vertical_lines;
  int width = 900, height = 650;  // pixels
};

/// Renders `plot` offscreen and writes it as PNG to `path`. Non-positive values are dropped from
/// log axes. Errors: no series with points, the PNG cannot be written.
Result<void> write_plot_png(const Plot& plot, const std::string& path);

}  // namespace trocar::viewer
