// SVG plots for the HTML report (see svg_plot.h).
#include "svg_plot.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace trocar::metrics::detail {

std::string html_escape(const std::string& s) {
  std::string out;
  out.reserve(s.size());
  for (char c : s) {
    switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      case '\'': out += "&#39;"; break;
      default: out += c;
    }
  }
  return out;
}

void decimate_keep_peaks(std::vector<double>& x, std::vector<double>& y, std::size_t max_points) {
  if (x.size() <= max_points || max_points < 2) return;
  const std::size_t bucket = (x.size() + max_points - 1) / max_points;
  std::vector<double> nx, ny;
  for (std::size_t b = 0; b < x.size(); b += bucket) {
    std::size_t best = b;
    for (std::size_t i = b; i < std::min(x.size(), b + bucket); ++i)
      if (std::fabs(y[i]) > std::fabs(y[best])) best = i;
    nx.push_back(x[best]);
    ny.push_back(y[best]);
  }
  x.swap(nx);
  y.swap(ny);
}

void decimate_stride(std::vector<double>& x, std::vector<double>& y, std::size_t max_points) {
  if (x.size() <= max_points || max_points < 2) return;
  const std::size_t k = (x.size() + max_points - 2) / (max_points - 1);
  std::vector<double> nx, ny;
  for (std::size_t i = 0; i < x.size(); i += k) {
    nx.push_back(x[i]);
    ny.push_back(y[i]);
  }
  if (nx.back() != x.back() || ny.back() != y.back()) {
    nx.push_back(x.back());
    ny.push_back(y.back());
  }
  x.swap(nx);
  y.swap(ny);
}

std::string fmt_px(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.1f", v);
  return buf;
}

namespace {

std::string num_attr(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.6g", v);
  return buf;
}

std::string tick_text(double v, double step) {
  char buf[32];
  const int decimals = step >= 1 ? 0 : static_cast<int>(std::ceil(-std::log10(step) + 1e-9));
  std::snprintf(buf, sizeof buf, "%.*f", std::min(decimals, 6), std::fabs(v) < step * 1e-6 ? 0.0 : v);
  return buf;
}

// a "nice" tick step (1, 2 or 5 times a power of ten) giving about `n` ticks over `range`
double nice_step(double range, int n) {
  if (!(range > 0)) return 1.0;
  const double raw = range / n;
  const double p = std::pow(10.0, std::floor(std::log10(raw)));
  const double m = raw / p;
  return (m < 1.5 ? 1 : m < 3.5 ? 2 : m < 7.5 ? 5 : 10) * p;
}

constexpr double kLeft = 64, kRight = 16, kTop = 30, kBottom = 44;  // px margins around the frame

}  // namespace

PlotArea plot_area(const Plot& p) {
  // category names get a deeper bottom margin: they are drawn slanted
  const double bottom = p.x_categories.empty() ? kBottom : kBottom + 36;
  return {kLeft, kTop, p.width - kLeft - kRight, p.height - kTop - bottom};
}

Window fit_window(Range x, Range y, double aspect, double margin, double min_extent) {
  const double cx = 0.5 * (x.lo + x.hi), cy = 0.5 * (y.lo + y.hi);
  double ex = std::fabs(x.hi - x.lo), ey = std::fabs(y.hi - y.lo);
  const double m = margin * std::max(ex, ey);
  ex = std::max(ex + 2 * m, min_extent);
  ey = std::max(ey + 2 * m, min_extent);
  if (aspect > 0) {
    if (ex / ey < aspect)
      ex = ey * aspect;
    else
      ey = ex / aspect;
  }
  return {{cx - 0.5 * ex, cx + 0.5 * ex}, {cy - 0.5 * ey, cy + 0.5 * ey}};
}

double nice_length(double about) {
  if (!(about > 0) || !std::isfinite(about)) return 1.0;
  const double p = std::pow(10.0, std::floor(std::log10(about)));
  const double m = about / p;
  return (m < 1.5 ? 1 : m < 3.5 ? 2 : m < 7.5 ? 5 : 10) * p;
}

std::string length_text(double metres) {
  char buf[32];
  if (metres >= 1.0)
    std::snprintf(buf, sizeof buf, "%g m", metres);
  else if (metres >= 0.01)
    std::snprintf(buf, sizeof buf, "%g cm", std::round(metres * 1e5) / 1e3);
  else
    std::snprintf(buf, sizeof buf, "%g mm", std::round(metres * 1e6) / 1e3);
  return buf;
}

std::string render_svg(const Plot& p) {
  const double W = p.width, H = p.height;
  const PlotArea area = plot_area(p);
  const double ox = area.left, oy = area.top, pw = area.width, ph = area.height;

  // data range: the series, the lines and the bands
  double x0 = INFINITY, x1 = -INFINITY, y0 = INFINITY, y1 = -INFINITY;
  for (const auto& s : p.series)
    for (std::size_t i = 0; i < s.x.size() && i < s.y.size(); ++i) {
      if (!std::isfinite(s.x[i]) || !std::isfinite(s.y[i])) continue;
      x0 = std::min(x0, s.x[i]);
      x1 = std::max(x1, s.x[i]);
      y0 = std::min(y0, s.y[i]);
      y1 = std::max(y1, s.y[i]);
    }
  const bool empty = !(x0 <= x1);
  if (empty) { x0 = 0; x1 = 1; y0 = 0; y1 = 1; }
  if (!p.x_categories.empty()) {
    x0 = 0.5;
    x1 = p.x_categories.size() + 0.5;
  }
  for (const auto& h : p.hlines) {
    if (!std::isfinite(h.y)) continue;
    y0 = std::min(y0, h.y);
    y1 = std::max(y1, h.y);
  }
  for (const auto& b : p.bands) {
    if (!std::isfinite(b.y0) || !std::isfinite(b.y1)) continue;
    y0 = std::min({y0, b.y0, b.y1});
    y1 = std::max({y1, b.y0, b.y1});
  }
  if (x1 - x0 < 1e-12) { x0 -= 0.5; x1 += 0.5; }
  if (y1 - y0 < 1e-12) { y0 -= 0.5; y1 += 0.5; }
  if (p.equal_aspect && !p.x_range && !p.y_range) {
    const Window w = fit_window({x0, x1}, {y0, y1}, pw / ph, 0.05, 1e-9);
    x0 = w.x.lo;
    x1 = w.x.hi;
    y0 = w.y.lo;
    y1 = w.y.hi;
  } else {
    const double my = 0.05 * (y1 - y0);
    y0 -= my;
    y1 += my;
  }
  if (p.x_range && p.x_range->hi > p.x_range->lo) {
    x0 = p.x_range->lo;
    x1 = p.x_range->hi;
  }
  if (p.y_range && p.y_range->hi > p.y_range->lo) {
    y0 = p.y_range->lo;
    y1 = p.y_range->hi;
  }
  auto X = [&](double x) { return ox + (x - x0) / (x1 - x0) * pw; };
  auto Y = [&](double y) { return oy + ph - (y - y0) / (y1 - y0) * ph; };
  auto clampY = [&](double y) { return std::clamp(Y(y), oy, oy + ph); };

  std::string o;
  o += "<svg xmlns=\"http://www.w3.org/2000/svg\" class=\"" + p.css_class + "\" width=\"" + fmt_px(W) +
       "\" height=\"" + fmt_px(H) + "\" viewBox=\"0 0 " + fmt_px(W) + " " + fmt_px(H) + "\" role=\"img\" data-x0=\"" +
       num_attr(x0) + "\" data-x1=\"" + num_attr(x1) + "\" data-y0=\"" + num_attr(y0) + "\" data-y1=\"" + num_attr(y1) +
       "\">\n";
  o += "<title>" + html_escape(p.title) + "</title>\n";
  o += "<rect x=\"0\" y=\"0\" width=\"" + fmt_px(W) + "\" height=\"" + fmt_px(H) + "\" fill=\"#fff\"/>\n";
  o += "<text x=\"" + fmt_px(W / 2) + "\" y=\"18\" text-anchor=\"middle\" font-size=\"14\" font-weight=\"bold\">" +
       html_escape(p.title) + "</text>\n";
  // bands under everything else
  for (const auto& b : p.bands) {
    if (!std::isfinite(b.y0) || !std::isfinite(b.y1)) continue;
    const double ya = clampY(std::max(b.y0, b.y1)), yb = clampY(std::min(b.y0, b.y1));
    o += "<rect class=\"band\" x=\"" + fmt_px(ox) + "\" y=\"" + fmt_px(ya) + "\" width=\"" + fmt_px(pw) + "\" height=\"" +
         fmt_px(std::max(yb - ya, 0.5)) + "\" fill=\"" + b.color + "\" fill-opacity=\"0.18\"/>";
    o += "<text x=\"" + fmt_px(ox + 4) + "\" y=\"" + fmt_px(yb - 3) + "\" font-size=\"10\" fill=\"" + b.color + "\">" +
         html_escape(b.label) + "</text>\n";
  }
  // axes and ticks
  o += "<rect class=\"frame\" x=\"" + fmt_px(ox) + "\" y=\"" + fmt_px(oy) + "\" width=\"" + fmt_px(pw) + "\" height=\"" +
       fmt_px(ph) + "\" fill=\"none\" stroke=\"#888\"/>\n";
  if (!p.x_categories.empty()) {
    for (std::size_t i = 0; i < p.x_categories.size(); ++i) {
      const double x = X(static_cast<double>(i + 1)), y = oy + ph + 12;
      o += "<line x1=\"" + fmt_px(x) + "\" y1=\"" + fmt_px(oy + ph) + "\" x2=\"" + fmt_px(x) + "\" y2=\"" + fmt_px(oy + ph + 4) +
           "\" stroke=\"#888\"/><text class=\"category\" x=\"" + fmt_px(x) + "\" y=\"" + fmt_px(y) +
           "\" text-anchor=\"end\" font-size=\"10\" transform=\"rotate(-30 " + fmt_px(x) + " " + fmt_px(y) + ")\">" +
           html_escape(p.x_categories[i]) + "</text>\n";
    }
  } else {
    // about one tick label per 80 px along x
    double xs = nice_step(x1 - x0, std::max(2, static_cast<int>(pw / 80)));
    if (p.integer_x) xs = std::max(1.0, std::round(xs));
    for (double t = std::ceil(x0 / xs) * xs; t <= x1 + 1e-9 * xs; t += xs)
      o += "<line x1=\"" + fmt_px(X(t)) + "\" y1=\"" + fmt_px(oy + ph) + "\" x2=\"" + fmt_px(X(t)) + "\" y2=\"" +
           fmt_px(oy + ph + 4) + "\" stroke=\"#888\"/><text x=\"" + fmt_px(X(t)) + "\" y=\"" + fmt_px(oy + ph + 16) +
           "\" text-anchor=\"middle\" font-size=\"10\">" + tick_text(t, xs) + "</text>\n";
  }
  // about one tick label per 50 px along y
  const double ys = nice_step(y1 - y0, std::max(2, static_cast<int>(ph / 50)));
  for (double t = std::ceil(y0 / ys) * ys; t <= y1 + 1e-9 * ys; t += ys)
    o += "<line x1=\"" + fmt_px(ox - 4) + "\" y1=\"" + fmt_px(Y(t)) + "\" x2=\"" + fmt_px(ox + pw) + "\" y2=\"" +
         fmt_px(Y(t)) + "\" stroke=\"#eee\"/><text x=\"" + fmt_px(ox - 6) + "\" y=\"" + fmt_px(Y(t) + 3) +
         "\" text-anchor=\"end\" font-size=\"10\">" + tick_text(t, ys) + "</text>\n";
  o += "<text class=\"x-label\" x=\"" + fmt_px(ox + pw / 2) + "\" y=\"" + fmt_px(H - 8) +
       "\" text-anchor=\"middle\" font-size=\"11\">" + html_escape(p.x_label) + "</text>\n";
  o += "<text class=\"y-label\" x=\"14\" y=\"" + fmt_px(oy + ph / 2) +
       "\" text-anchor=\"middle\" font-size=\"11\" transform=\"rotate(-90 14 " + fmt_px(oy + ph / 2) + ")\">" +
       html_escape(p.y_label) + "</text>\n";
  if (empty)
    o += "<text x=\"" + fmt_px(ox + pw / 2) + "\" y=\"" + fmt_px(oy + ph / 2) +
         "\" text-anchor=\"middle\" fill=\"#999\">no data</text>\n";
  // threshold lines
  for (const auto& h : p.hlines) {
    if (!std::isfinite(h.y)) continue;
    o += "<line class=\"threshold\" x1=\"" + fmt_px(ox) + "\" y1=\"" + fmt_px(Y(h.y)) + "\" x2=\"" + fmt_px(ox + pw) +
         "\" y2=\"" + fmt_px(Y(h.y)) + "\" stroke=\"" + h.color + "\" stroke-dasharray=\"6 4\"/>";
    o += "<text x=\"" + fmt_px(ox + pw - 4) + "\" y=\"" + fmt_px(Y(h.y) - 4) + "\" text-anchor=\"end\" font-size=\"10\" fill=\"" +
         h.color + "\">" + html_escape(h.label) + "</text>\n";
  }
  // series and legend
  double ly = oy + 12;
  const double bar_w = 0.6 * pw / std::max(1.0, x1 - x0);
  for (const auto& s : p.series) {
    const std::size_t n = std::min(s.x.size(), s.y.size());
    if (s.bars)
      for (std::size_t i = 0; i < n; ++i) {
        if (!std::isfinite(s.x[i]) || !std::isfinite(s.y[i])) continue;
        const double top = clampY(s.y[i]);
        o += "<rect class=\"bar\" x=\"" + fmt_px(X(s.x[i]) - 0.5 * bar_w) + "\" y=\"" + fmt_px(top) + "\" width=\"" +
             fmt_px(bar_w) + "\" height=\"" + fmt_px(oy + ph - top) + "\" fill=\"" + s.color + "\" fill-opacity=\"0.55\"/>";
      }
    if (s.line && !s.bars) {
      std::string pts;
      pts.reserve(n * 14);
      for (std::size_t i = 0; i < n; ++i) {
        if (!std::isfinite(s.x[i]) || !std::isfinite(s.y[i])) continue;
        pts += fmt_px(X(s.x[i]));
        pts += ',';
        pts += fmt_px(Y(s.y[i]));
        pts += ' ';
      }
      o += "<polyline class=\"series\" fill=\"none\" stroke=\"" + s.color + "\" stroke-width=\"1.2\" points=\"" + pts +
           "\"/>\n";
    }
    if (s.markers)
      for (std::size_t i = 0; i < n; ++i)
        if (std::isfinite(s.x[i]) && std::isfinite(s.y[i]))
          o += "<circle cx=\"" + fmt_px(X(s.x[i])) + "\" cy=\"" + fmt_px(Y(s.y[i])) + "\" r=\"3\" fill=\"" + s.color + "\"/>";
    if (!s.name.empty()) {
      o += "<rect x=\"" + fmt_px(ox + 8) + "\" y=\"" + fmt_px(ly - 8) + "\" width=\"10\" height=\"3\" fill=\"" + s.color +
           "\"/><text x=\"" + fmt_px(ox + 22) + "\" y=\"" + fmt_px(ly - 4) + "\" font-size=\"10\">" + html_escape(s.name) +
           "</text>\n";
      ly += 13;
    }
  }
  if (p.scale_bar) {
    // about a fifth of the frame's width, bottom right inside the frame
    const double len = nice_length(0.2 * (x1 - x0));
    const double px_len = len / (x1 - x0) * pw;
    const double xb = ox + pw - 10 - px_len, yb = oy + ph - 10;
    o += "<g class=\"scale-bar\" data-length-m=\"" + num_attr(len) + "\"><line x1=\"" + fmt_px(xb) + "\" y1=\"" + fmt_px(yb) +
         "\" x2=\"" + fmt_px(xb + px_len) + "\" y2=\"" + fmt_px(yb) + "\" stroke=\"#222\" stroke-width=\"3\"/><text x=\"" +
         fmt_px(xb + 0.5 * px_len) + "\" y=\"" + fmt_px(yb - 5) + "\" text-anchor=\"middle\" font-size=\"10\">" +
         length_text(len) + "</text></g>\n";
  }
  o += "</svg>\n";
  return o;
}

}  // namespace trocar::metrics::detail
