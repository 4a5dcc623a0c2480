// A minimal SVG plot writer for the HTML reports: axes with ticks, several series (lines, markers,
// bars), horizontal lines (pass marks, thresholds) and shaded bands (the expert band), category
// axes (trainee names), fixed or data ranges, equal aspect filled to the plot area and a length
// scale bar (tool paths). Output is inline SVG text.
#pragma once

#include <optional>
#include <string>
#include <vector>

namespace trocar::metrics::detail {

struct Series {
  std::string name;
  std::string color;          // CSS colour
  std::vector<double> x, y;   // same length
  bool markers = false;       // draw points (for score histories)
  bool line = true;           // false: points only
  bool bars = false;          // bars from the bottom of the axis to each value
};

struct HLine {
  double y = 0.0;
  std::string label;
  std::string color = "#c0392b";
};

/// A shaded horizontal band, e.g. the expert band (median +- spread).
struct HBand {
  double y0 = 0.0, y1 = 0.0;
  std::string label;
  std::string color = "#2ca02c";
};

/// An axis range (data units). Equal lo and hi is widened by the renderer.
struct Range {
  double lo = 0.0, hi = 0.0;
};

struct Plot {
  std::string title, x_label, y_label;
  std::vector<Series> series;
  std::vector<HLine> hlines;
  std::vector<HBand> bands;
  /// Same scale on both axes; the shorter data range is widened about its centre to fill the
  /// plot area (fit_window), so the data is never drawn as a sliver.
  bool equal_aspect = false;
  std::optional<Range> x_range, y_range;  // fixed ranges, drawn exactly (no padding)
  std::vector<std::string> x_categories;  // names of x = 1..n (tick labels instead of numbers)
  bool scale_bar = false;                 // a length scale bar (both axes in m)
  bool integer_x = false;                 // x ticks on whole numbers only (attempts)
  int width = 520, height = 320;
  std::string css_class = "plot";
};

/// The frame inside the plot's margins (pixels).
struct PlotArea {
  double left = 0, top = 0, width = 0, height = 0;
};
PlotArea plot_area(const Plot& p);

/// The equal-aspect window (same data units per pixel on both axes) that shows the box
/// `x` x `y` in an area `aspect` = width / height pixels: `margin` (fraction of the larger extent)
/// is added on every side, each extent is at least `min_extent`, and the shorter one is then widened
/// about its centre until the window has the area's aspect.
struct Window {
  Range x, y;
};
Window fit_window(Range x, Range y, double aspect, double margin, double min_extent);

/// A "nice" length (1, 2 or 5 times a power of ten) close to `about` (> 0), and its text ("2 cm").
double nice_length(double about);
std::string length_text(double metres);

/// Renders the plot as an <svg> element (empty data gives an axes frame with a "no data" note).
/// The element carries its axis ranges as data-x0, data-x1, data-y0, data-y1.
std::string render_svg(const Plot& p);

/// Keeps at most `max_points` points; for each bucket the sample with the largest |y| survives
/// (so force and speed peaks stay visible).
void decimate_keep_peaks(std::vector<double>& x, std::vector<double>& y, std::size_t max_points);
/// Keeps every k-th point (and the last), at most `max_points`.
void decimate_stride(std::vector<double>& x, std::vector<double>& y, std::size_t max_points);

/// Escapes &, <, >, ", ' for HTML/SVG text and attribute values.
std::string html_escape(const std::string& s);

/// "%.1f" of a pixel coordinate.
std::string fmt_px(double v);

}  // namespace trocar::metrics::detail
