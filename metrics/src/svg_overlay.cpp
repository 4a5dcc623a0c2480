// Tool paths over a rendered still of the scene (see svg_overlay.h).
#include "svg_overlay.h"

#include <cmath>
#include <cstdio>

#include "svg_plot.h"

namespace trocar::metrics::detail {

namespace {

std::string length_attr(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.6g", v);
  return buf;
}

}  // namespace

std::string base64(const std::string& bytes) {
  static const char* const kAlphabet = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  out.reserve((bytes.size() + 2) / 3 * 4);
  std::size_t i = 0;
  for (; i + 2 < bytes.size(); i += 3) {
    const unsigned v = static_cast<unsigned char>(bytes[i]) << 16 | static_cast<unsigned char>(bytes[i + 1]) << 8 |
                       static_cast<unsigned char>(bytes[i + 2]);
    out += kAlphabet[v >> 18 & 63];
    out += kAlphabet[v >> 12 & 63];
    out += kAlphabet[v >> 6 & 63];
    out += kAlphabet[v & 63];
  }
  if (i < bytes.size()) {
    const bool two = i + 1 < bytes.size();
    const unsigned v = static_cast<unsigned char>(bytes[i]) << 16 | (two ? static_cast<unsigned char>(bytes[i + 1]) << 8 : 0u);
    out += kAlphabet[v >> 18 & 63];
    out += kAlphabet[v >> 12 & 63];
    out += two ? kAlphabet[v >> 6 & 63] : '=';
    out += '=';
  }
  return out;
}

bool project(const std::array<double, 12>& m, const std::array<double, 3>& p, double* px, double* py) {
  const double u = m[0] * p[0] + m[1] * p[1] + m[2] * p[2] + m[3];
  const double v = m[4] * p[0] + m[5] * p[1] + m[6] * p[2] + m[7];
  const double w = m[8] * p[0] + m[9] * p[1] + m[10] * p[2] + m[11];
  if (!(w > 1e-12) || !std::isfinite(u) || !std::isfinite(v)) return false;
  *px = u / w;
  *py = v / w;
  return true;
}

double metres_per_pixel(const std::array<double, 12>& m) {
  if (m[8] != 0 || m[9] != 0 || m[10] != 0 || !(m[11] > 0)) return 0.0;
  // pixels per metre along world x (the image's horizontal for the view from above)
  const double ppm = std::hypot(m[0], m[4]) / m[11];
  return ppm > 0 ? 1.0 / ppm : 0.0;
}

std::string render_overlay_svg(const std::string& id, const std::string& title, const SceneStill& still,
                               const std::vector<OverlayPath>& paths) {
  constexpr double kTop = 26, kBottom = 22;  // px for the title and the caption
  const double W = still.width, H = still.height + kTop + kBottom;
  std::string o = "<svg xmlns=\"http://www.w3.org/2000/svg\" class=\"plot scene\" width=\"" + fmt_px(W) + "\" height=\"" +
                  fmt_px(H) + "\" viewBox=\"0 0 " + fmt_px(W) + " " + fmt_px(H) + "\" role=\"img\">\n";
  o += "<title>" + html_escape(title) + "</title>\n";
  o += "<rect x=\"0\" y=\"0\" width=\"" + fmt_px(W) + "\" height=\"" + fmt_px(H) + "\" fill=\"#fff\"/>\n";
  o += "<text x=\"" + fmt_px(W / 2) + "\" y=\"18\" text-anchor=\"middle\" font-size=\"14\" font-weight=\"bold\">" +
       html_escape(title) + "</text>\n";
  o += "<image class=\"still\" x=\"0\" y=\"" + fmt_px(kTop) + "\" width=\"" + std::to_string(still.width) +
       "\" height=\"" + std::to_string(still.height) + "\" href=\"data:image/png;base64," + base64(still.png) + "\"/>\n";
  // the paths are clipped to the image: a perspective view may put far points outside it
  o += "<clipPath id=\"" + id + "\"><rect x=\"0\" y=\"0\" width=\"" + std::to_string(still.width) + "\" height=\"" +
       std::to_string(still.height) + "\"/></clipPath>\n";
  o += "<g transform=\"translate(0 " + fmt_px(kTop) + ")\" clip-path=\"url(#" + id + ")\">\n";
  double ly = 16;
  for (const auto& path : paths) {
    std::string pts;
    pts.reserve(path.points.size() * 14);
    double u, v;
    for (const auto& p : path.points) {
      if (!project(still.world_to_pixel, p, &u, &v)) continue;
      pts += fmt_px(u);
      pts += ',';
      pts += fmt_px(v);
      pts += ' ';
    }
    // a dark casing under the coloured line keeps the path visible on pale and dark tissue
    o += "<polyline fill=\"none\" stroke=\"#000\" stroke-opacity=\"0.6\" stroke-width=\"3.5\" points=\"" + pts + "\"/>\n";
    o += "<polyline class=\"series\" fill=\"none\" stroke=\"" + path.color + "\" stroke-width=\"1.8\" points=\"" + pts +
         "\"/>\n";
    if (!path.points.empty() && project(still.world_to_pixel, path.points.front(), &u, &v))
      o += "<circle class=\"start\" cx=\"" + fmt_px(u) + "\" cy=\"" + fmt_px(v) + "\" r=\"4\" fill=\"#fff\" stroke=\"" +
           path.color + "\" stroke-width=\"2\"/>\n";
    o += "<rect x=\"8\" y=\"" + fmt_px(ly - 8) + "\" width=\"10\" height=\"3\" fill=\"" + path.color + "\"/><text x=\"22\" y=\"" +
         fmt_px(ly - 4) + "\" font-size=\"11\" fill=\"#fff\">" + html_escape(path.name) + " (circle: start)</text>\n";
    ly += 14;
  }
  if (const double mpp = metres_per_pixel(still.world_to_pixel); mpp > 0) {
    const double len = nice_length(0.2 * still.width * mpp);
    const double px_len = len / mpp;
    const double xb = still.width - 12 - px_len, yb = still.height - 12;
    o += "<g class=\"scale-bar\" data-length-m=\"" + length_attr(len) + "\"><line x1=\"" + fmt_px(xb) + "\" y1=\"" +
         fmt_px(yb) + "\" x2=\"" + fmt_px(xb + px_len) + "\" y2=\"" + fmt_px(yb) +
         "\" stroke=\"#fff\" stroke-width=\"3\"/><text x=\"" + fmt_px(xb + 0.5 * px_len) + "\" y=\"" + fmt_px(yb - 6) +
         "\" text-anchor=\"middle\" font-size=\"11\" fill=\"#fff\">" + length_text(len) + "</text></g>\n";
  }
  o += "</g>\n";
  o += "<text class=\"caption\" x=\"4\" y=\"" + fmt_px(H - 7) + "\" font-size=\"10\" fill=\"#555\">" +
       html_escape(still.caption) + "</text>\n";
  o += "</svg>\n";
  return o;
}

}  // namespace trocar::metrics::detail
