// Reading the report's SVG plots back from HTML (as written, or as Chromium's --dump-dom gives it):
// the plot elements of a class, and the boxes of their frame and drawn polylines (pixels).
#pragma once

#include <algorithm>
#include <cmath>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

namespace trocar::test {

struct Box {
  double x0 = INFINITY, y0 = INFINITY, x1 = -INFINITY, y1 = -INFINITY;
  bool empty() const { return !(x0 <= x1); }
  double width() const { return x1 - x0; }
  double height() const { return y1 - y0; }
};

/// The <svg ...>...</svg> elements whose class attribute starts with `css_class`.
inline std::vector<std::string> svg_elements(const std::string& html, const std::string& css_class) {
  std::vector<std::string> out;
  const std::string open = "<svg ";
  for (auto p = html.find(open); p != std::string::npos; p = html.find(open, p + 1)) {
    const auto end = html.find("</svg>", p);
    if (end == std::string::npos) break;
    const std::string el = html.substr(p, end + 6 - p);
    const auto head = el.substr(0, el.find('>'));
    if (head.find("class=\"" + css_class) != std::string::npos) out.push_back(el);
  }
  return out;
}

/// The box of every point of the polylines of class "series" in an SVG element.
inline Box series_box(const std::string& svg) {
  Box b;
  const std::regex re("<polyline class=\"series\"[^>]*points=\"([^\"]*)\"");
  for (std::sregex_iterator it(svg.begin(), svg.end(), re), end; it != end; ++it) {
    std::stringstream ss((*it)[1].str());
    std::string pt;
    while (ss >> pt) {
      const auto c = pt.find(',');
      if (c == std::string::npos) continue;
      const double x = std::stod(pt.substr(0, c)), y = std::stod(pt.substr(c + 1));
      b.x0 = std::min(b.x0, x);
      b.x1 = std::max(b.x1, x);
      b.y0 = std::min(b.y0, y);
      b.y1 = std::max(b.y1, y);
    }
  }
  return b;
}

/// The plot frame (rect class "frame"), or an <image>'s box for a still.
inline Box frame_box(const std::string& svg) {
  std::smatch m;
  const std::regex frame("<rect class=\"frame\" x=\"([-0-9.]+)\" y=\"([-0-9.]+)\" width=\"([-0-9.]+)\" height=\"([-0-9.]+)\"");
  const std::regex image("<image class=\"still\" x=\"([-0-9.]+)\" y=\"([-0-9.]+)\" width=\"([-0-9.]+)\" height=\"([-0-9.]+)\"");
  Box b;
  if (std::regex_search(svg, m, frame) || std::regex_search(svg, m, image)) {
    b.x0 = std::stod(m[1]);
    b.y0 = std::stod(m[2]);
    b.x1 = b.x0 + std::stod(m[3]);
    b.y1 = b.y0 + std::stod(m[4]);
  }
  return b;
}

}  // namespace trocar::test
