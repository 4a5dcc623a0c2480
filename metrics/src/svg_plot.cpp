// SVG line plots for the HTML report (see svg_plot.h).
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

namespace {

std::string fmt(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.1f", v);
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

}  // namespace

std::string render_svg(const Plot& p) {
  const double left = 64, right = 16, top = 30, bottom = 44;
  const double W = p.width, H = p.height;
  double pw = W - left - right, ph = H - top - bottom;

  // data range
  double x0 = INFINITY, x1 = -INFINITY, y0 = INFINITY, y1 = -INFINITY;
  for (const auto& s : p.series)
    for (std::size_t i = 0; i < s.x.size(); ++i) {
      if (!std::isfinite(s.x[i]) || !std::isfinite(s.y[i])) continue;
      x0 = std::min(x0, s.x[i]);
      x1 = std::max(x1, s.x[i]);
      y0 = std::min(y0, s.y[i]);
      y1 = std::max(y1, s.y[i]);
    }
  const bool empty = !(x0 <= x1);
  if (empty) { x0 = 0; x1 = 1; y0 = 0; y1 = 1; }
  for (const auto& h : p.hlines) {
    y0 = std::min(y0, h.y);
    y1 = std::max(y1, h.y);
  }
  if (x1 - x0 < 1e-12) { x0 -= 0.5; x1 += 0.5; }
  if (y1 - y0 < 1e-12) { y0 -= 0.5; y1 += 0.5; }
  {
    const double my = 0.05 * (y1 - y0);
    y0 -= my;
    y1 += my;
  }
  double ox = left, oy = top;
  if (p.equal_aspect) {
    // one data unit is the same number of pixels on both axes: shrink the longer side
    const double sx = pw / (x1 - x0), sy = ph / (y1 - y0), s = std::min(sx, sy);
    const double npw = s * (x1 - x0), nph = s * (y1 - y0);
    ox += 0.5 * (pw - npw);
    oy += 0.5 * (ph - nph);
    pw = npw;
    ph = nph;
  }
  auto X = [&](double x) { return ox + (x - x0) / (x1 - x0) * pw; };
  auto Y = [&](double y) { return oy + ph - (y - y0) / (y1 - y0) * ph; };

  std::string o;
  o += "<svg xmlns=\"http://www.w3.org/2000/svg\" class=\"" + p.css_class + "\" width=\"" + fmt(W) +
       "\" height=\"" + fmt(H) + "\" viewBox=\"0 0 " + fmt(W) + " " + fmt(H) + "\" role=\"img\">\n";
  o += "<title>" + html_escape(p.title) + "</title>\n";
  o += "<rect x=\"0\" y=\"0\" width=\"" + fmt(W) + "\" height=\"" + fmt(H) + "\" fill=\"#fff\"/>\n";
  o += "<text x=\"" + fmt(W / 2) + "\" y=\"18\" text-anchor=\"middle\" font-size=\"14\" font-weight=\"bold\">" +
       html_escape(p.title) + "</text>\n";
  // axes and ticks
  o += "<rect class=\"frame\" x=\"" + fmt(ox) + "\" y=\"" + fmt(oy) + "\" width=\"" + fmt(pw) + "\" height=\"" + fmt(ph) +
       "\" fill=\"none\" stroke=\"#888\"/>\n";
  // about one tick label per 80 px along x and per 50 px along y
  const double xs = nice_step(x1 - x0, std::max(2, static_cast<int>(pw / 80))),
               ys = nice_step(y1 - y0, std::max(2, static_cast<int>(ph / 50)));
  for (double t = std::ceil(x0 / xs) * xs; t <= x1 + 1e-9 * xs; t += xs) {
    o += "<line x1=\"" + fmt(X(t)) + "\" y1=\"" + fmt(oy + ph) + "\" x2=\"" + fmt(X(t)) + "\" y2=\"" + fmt(oy + ph + 4) +
         "\" stroke=\"#888\"/><text x=\"" + fmt(X(t)) + "\" y=\"" + fmt(oy + ph + 16) +
         "\" text-anchor=\"middle\" font-size=\"10\">" + tick_text(t, xs) + "</text>\n";
  }
  for (double t = std::ceil(y0 / ys) * ys; t <= y1 + 1e-9 * ys; t += ys) {
    o += "<line x1=\"" + fmt(ox - 4) + "\" y1=\"" + fmt(Y(t)) + "\" x2=\"" + fmt(ox + pw) + "\" y2=\"" + fmt(Y(t)) +
         "\" stroke=\"#eee\"/><text x=\"" + fmt(ox - 6) + "\" y=\"" + fmt(Y(t) + 3) +
         "\" text-anchor=\"end\" font-size=\"10\">" + tick_text(t, ys) + "</text>\n";
  }
  o += "<text x=\"" + fmt(ox + pw / 2) + "\" y=\"" + fmt(H - 8) + "\" text-anchor=\"middle\" font-size=\"11\">" +
       html_escape(p.x_label) + "</text>\n";
  o += "<text x=\"14\" y=\"" + fmt(oy + ph / 2) + "\" text-anchor=\"middle\" font-size=\"11\" transform=\"rotate(-90 14 " +
       fmt(oy + ph / 2) + ")\">" + html_escape(p.y_label) + "</text>\n";
  if (empty)
    o += "<text x=\"" + fmt(ox + pw / 2) + "\" y=\"" + fmt(oy + ph / 2) + "\" text-anchor=\"middle\" fill=\"#999\">no data</text>\n";
  // threshold lines
  for (const auto& h : p.hlines) {
    o += "<line class=\"threshold\" x1=\"" + fmt(ox) + "\" y1=\"" + fmt(Y(h.y)) + "\" x2=\"" + fmt(ox + pw) + "\" y2=\"" +
         fmt(Y(h.y)) + "\" stroke=\"" + h.color + "\" stroke-dasharray=\"6 4\"/>";
    o += "<text x=\"" + fmt(ox + pw - 4) + "\" y=\"" + fmt(Y(h.y) - 4) + "\" text-anchor=\"end\" font-size=\"10\" fill=\"" +
         h.color + "\">" + html_escape(h.label) + "</text>\n";
  }
  // series and legend
  double ly = oy + 12;
  for (const auto& s : p.series) {
    std::string pts;
    pts.reserve(s.x.size() * 14);
    for (std::size_t i = 0; i < s.x.size(); ++i) {
      if (!std::isfinite(s.x[i]) || !std::isfinite(s.y[i])) continue;
      pts += fmt(X(s.x[i]));
      pts += ',';
      pts += fmt(Y(s.y[i]));
      pts += ' ';
    }
    o += "<polyline class=\"series\" fill=\"none\" stroke=\"" + s.color + "\" stroke-width=\"1.2\" points=\"" + pts + "\"/>\n";
    if (s.markers)
      for (std::size_t i = 0; i < s.x.size(); ++i)
        o += "<circle cx=\"" + fmt(X(s.x[i])) + "\" cy=\"" + fmt(Y(s.y[i])) + "\" r=\"3\" fill=\"" + s.color + "\"/>";
    if (!s.name.empty()) {
      o += "<rect x=\"" + fmt(ox + 8) + "\" y=\"" + fmt(ly - 8) + "\" width=\"10\" height=\"3\" fill=\"" + s.color +
           "\"/><text x=\"" + fmt(ox + 22) + "\" y=\"" + fmt(ly - 4) + "\" font-size=\"10\">" + html_escape(s.name) + "</text>\n";
      ly += 13;
    }
  }
  o += "</svg>\n";
  return o;
}

}  // namespace trocar::metrics::detail
