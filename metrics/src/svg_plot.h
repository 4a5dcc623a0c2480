// A minimal SVG line-plot writer for the HTML reports: axes with ticks, several series, horizontal
// threshold lines, optional equal aspect (for tool-path projections). Output is inline SVG text.
#pragma once

#include <string>
#include <vector>

namespace trocar::metrics::detail {

struct Series {
  std::string name;
  std::string color;          // CSS colour
  std::vector<double> x, y;   // same length
  bool markers = false;       // draw points (for score histories)
};

struct HLine {
  double y = 0.0;
  std::string label;
  std::string color = "#c0392b";
};

struct Plot {
  std::string title, x_label, y_label;
  std::vector<Series> series;
  std::vector<HLine> hlines;
  bool equal_aspect = false;  // same scale on both axes
  int width = 520, height = 320;
  std::string css_class = "plot";
};

/// Renders the plot as an <svg> element (empty data gives an axes frame with a "no data" note).
std::string render_svg(const Plot& p);

/// Keeps at most `max_points` points; for each bucket the sample with the largest |y| survives
/// (so force and speed peaks stay visible).
void decimate_keep_peaks(std::vector<double>& x, std::vector<double>& y, std::size_t max_points);
/// Keeps every k-th point (and the last), at most `max_points`.
void decimate_stride(std::vector<double>& x, std::vector<double>& y, std::size_t max_points);

/// Escapes &, <, >, " for HTML/SVG text.
std::string html_escape(const std::string& s);

}  // namespace trocar::metrics::detail
