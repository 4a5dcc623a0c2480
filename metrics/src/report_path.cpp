// The session's tool paths for the report: bounds per instrument and the windows of the path views,
// each scaled to the path with equal aspect (a 10 cm path fills its plot whatever its shape).
#include <algorithm>
#include <cmath>

#include "report_internal.h"
#include "svg_plot.h"
#include "trocar/metrics/metrics.h"

namespace trocar::metrics::detail {

using json::Value;

namespace {

Value vec3(const double v[3]) {
  Value a = Value::array();
  for (int k = 0; k < 3; ++k) a.push(v[k]);
  return a;
}

Value range(const Range& r) {
  Value a = Value::array();
  a.push(r.lo);
  a.push(r.hi);
  return a;
}

// The margin around the path (fraction of its larger extent) and the smallest window (m): a path
// of a few mm is shown in a 1 cm window, not blown up to look like a long one.
constexpr double kPathMargin = 0.1, kMinWindow = 0.01;

}  // namespace

Value path_model(const SessionInfo& info, const std::vector<ToolSample>& samples) {
  Value out = Value::object();
  int n_inst = static_cast<int>(info.instruments.size());
  for (const auto& s : samples) n_inst = std::max(n_inst, s.instrument + 1);
  double lo[3] = {INFINITY, INFINITY, INFINITY}, hi[3] = {-INFINITY, -INFINITY, -INFINITY};
  Value insts = Value::array();
  for (int i = 0; i < n_inst; ++i) {
    double a[3] = {INFINITY, INFINITY, INFINITY}, b[3] = {-INFINITY, -INFINITY, -INFINITY};
    std::size_t n = 0;
    for (const auto& s : samples) {
      if (s.instrument != i) continue;
      bool finite = true;
      for (int k = 0; k < 3; ++k) finite = finite && std::isfinite(s.pos[k]);
      if (!finite) continue;
      ++n;
      for (int k = 0; k < 3; ++k) {
        a[k] = std::min(a[k], static_cast<double>(s.pos[k]));
        b[k] = std::max(b[k], static_cast<double>(s.pos[k]));
      }
    }
    Value o = Value::object();
    o.set("instrument", i);
    o.set("name", i < static_cast<int>(info.instruments.size()) ? info.instruments[static_cast<std::size_t>(i)]
                                                                 : "instrument " + std::to_string(i));
    o.set("samples", static_cast<long long>(n));
    o.set("min", n ? vec3(a) : Value());
    o.set("max", n ? vec3(b) : Value());
    insts.push(o);
    for (int k = 0; k < 3; ++k) {
      lo[k] = std::min(lo[k], a[k]);
      hi[k] = std::max(hi[k], b[k]);
    }
  }
  out.set("instruments", insts);
  const bool any = lo[0] <= hi[0];
  out.set("min", any ? vec3(lo) : Value());
  out.set("max", any ? vec3(hi) : Value());
  Value views = Value::array();
  if (any) {
    Plot probe;
    probe.width = kPathPlotWidth;
    probe.height = kPathPlotHeight;
    const PlotArea area = plot_area(probe);
    struct View {
      const char* name;
      const char* title;
      int a, b;
    };
    for (const View& v : {View{"above", "from above (x-y)", 0, 1}, View{"front", "from the front (x-z)", 0, 2},
                          View{"side", "from the side (y-z)", 1, 2}}) {
      const Window w = fit_window({lo[v.a], hi[v.a]}, {lo[v.b], hi[v.b]}, area.width / area.height, kPathMargin, kMinWindow);
      Value o = Value::object();
      o.set("view", v.name);
      o.set("title", v.title);
      Value axes = Value::array();
      axes.push(std::string(1, static_cast<char>('x' + v.a)));
      axes.push(std::string(1, static_cast<char>('x' + v.b)));
      o.set("axes", axes);
      o.set("x_range", range(w.x));
      o.set("y_range", range(w.y));
      o.set("scale_bar_m", nice_length(0.2 * (w.x.hi - w.x.lo)));
      views.push(o);
    }
  }
  out.set("views", views);
  return out;
}

}  // namespace trocar::metrics::detail
