// HTML reports: the shared page style and the session page (the trainee and cohort pages are in
// report_html_progress.cpp). One self-contained file per report: inline CSS and SVG, stills as
// data URIs, no scripts.
#include <algorithm>
#include <cmath>
#include <cstdio>

#include "report_internal.h"
#include "svg_overlay.h"
#include "svg_plot.h"
#include "trocar/metrics/metrics.h"

namespace trocar::metrics::detail {

using json::Value;

const char* const kSeriesColors[8] = {"#1f77b4", "#ff7f0e", "#2ca02c", "#9467bd",
                                      "#8c564b", "#e377c2", "#17becf", "#7f7f7f"};

std::string html_num(const Value& v, int decimals) {
  if (!v.is_number()) return "&ndash;";
  char buf[48];
  std::snprintf(buf, sizeof buf, "%.*f", decimals, v.as_number());
  return buf;
}

std::string html_text(const Value& v) { return html_escape(v.is_string() ? v.as_string() : v.dump()); }

std::string page_head(const std::string& title) {
  return "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n<title>" + html_escape(title) +
         "</title>\n<style>\n"
         "body{font-family:sans-serif;margin:24px;color:#222;max-width:1140px}\n"
         "h1{font-size:22px}h2{font-size:17px;margin-top:28px;border-bottom:1px solid #ddd}h3{font-size:15px}\n"
         "table{border-collapse:collapse;font-size:13px}td,th{padding:3px 8px;border-bottom:1px solid #eee;text-align:left}\n"
         "th{background:#f4f4f4}td.n{text-align:right;font-variant-numeric:tabular-nums}\n"
         ".pass{color:#1a7f37;font-weight:bold}.fail{color:#c0392b;font-weight:bold}\n"
         "td.expert{background:#e3f4e6}td.off{background:#fbe4e1}p.note{color:#555;font-size:13px}\n"
         ".plots{display:flex;flex-wrap:wrap;gap:12px}svg.plot{border:1px solid #ddd}\n"
         "</style>\n</head>\n<body>\n";
}

namespace {

constexpr std::size_t kMaxPlotPoints = 1500;

Range range_of(const Value& a) { return {a.items().at(0).as_number(), a.items().at(1).as_number()}; }

// The scene stills under the path: from above over a window around the path, and the scope's view.
std::string scene_views(const SessionInfo& info, const Value& path, const std::vector<ToolSample>& samples,
                        const ReportRequest& request) {
  if (path["min"].is_null()) return "";
  if (!request.stills) {
    const std::string why = request.no_stills_reason.empty() ? "no renderer was given" : request.no_stills_reason;
    return "<p class=\"note\" id=\"no-scene\">No rendered scene under the path (" + html_escape(why) +
           "); the path is drawn on plain axes below.</p>\n";
  }
  std::vector<OverlayPath> paths;
  for (const auto& inst : path["instruments"].items()) {
    const int i = static_cast<int>(inst["instrument"].as_number());
    OverlayPath p{inst["name"].as_string(), kSeriesColors[i % 8], {}};
    std::size_t n = 0;
    for (const auto& s : samples) n += s.instrument == i ? 1 : 0;
    const std::size_t stride = std::max<std::size_t>(1, n / kMaxPlotPoints);
    std::size_t k = 0;
    for (const auto& s : samples)
      if (s.instrument == i && (k++ % stride == 0 || k == n)) p.points.push_back({s.pos[0], s.pos[1], s.pos[2]});
    if (!p.points.empty()) paths.push_back(std::move(p));
  }
  // from above: the path's box with a quarter of its size around it, at least 8 cm across, so the
  // anatomy around the path is in view
  const Value &lo = path["min"], &hi = path["max"];
  StillRequest above;
  above.view = StillRequest::View::Above;
  const Window w = fit_window({lo.items()[0].as_number(), hi.items()[0].as_number()},
                              {lo.items()[1].as_number(), hi.items()[1].as_number()},
                              static_cast<double>(above.width) / above.height, 0.25, 0.08);
  above.centre = {0.5 * (w.x.lo + w.x.hi), 0.5 * (w.y.lo + w.y.hi),
                  0.5 * (lo.items()[2].as_number() + hi.items()[2].as_number())};
  above.width_m = w.x.hi - w.x.lo;
  above.height_m = w.y.hi - w.y.lo;
  StillRequest scope;
  scope.view = StillRequest::View::Scope;
  std::string o, notes;
  int k = 0;
  for (const StillRequest* r : {&above, &scope}) {
    const char* title = r == &above ? "Tool path over the scene, from above" : "Tool path over the scene, through the scope";
    auto still = request.stills(info, *r);
    if (!still || still->png.empty() || still->width <= 0 || still->height <= 0) {
      notes += "<p class=\"note\">" + html_escape(title) + ": no image (" +
               html_escape(still ? std::string("the renderer returned an empty image") : still.error().message()) +
               ").</p>\n";
      continue;
    }
    o += render_overlay_svg("scene-clip-" + std::to_string(k++), title, *still, paths);
  }
  return (o.empty() ? "" : "<div class=\"plots\">\n" + o + "</div>\n") + notes;
}

Result<std::string> session_html(Store& store, const Value& m, const ReportRequest& request) {
  const Value& s = m["session"];
  const auto id = static_cast<std::int64_t>(s["id"].as_number());
  std::string o = page_head("Trocar session " + std::to_string(id) + " - " + s["trainee"].as_string());
  o += "<h1>Session " + std::to_string(id) + ": " + html_text(s["trainee"]) + " &middot; " + html_text(s["scenario"]) +
       " " + html_text(s["scenario_version"]) + "</h1>\n";
  const Value& sc = m["score"];
  o += "<table class=\"summary\">\n";
  o += "<tr><th>Started</th><td>" + html_text(s["start_utc"]) + "</td></tr>\n";
  o += "<tr><th>Duration</th><td>" + html_num(s["duration_s"], 1) + " s</td></tr>\n";
  o += "<tr><th>Outcome</th><td>" + html_text(s["outcome"]) +
       (s["abort_reason"].as_string().empty() ? "" : " (" + html_text(s["abort_reason"]) + ")") + "</td></tr>\n";
  if (sc.is_object()) {
    const bool pass = sc["passed"].as_bool();
    o += "<tr><th>Score</th><td><span id=\"score\" class=\"" + std::string(pass ? "pass" : "fail") + "\">" +
         html_num(sc["score"], 1) + " / 100 " + (pass ? "PASS" : "FAIL") + "</span>";
    if (sc["critical_failure"].as_bool()) o += " &mdash; critical error: " + html_text(sc["critical_reason"]);
    o += "</td></tr>\n";
    if (sc["fls_raw"].is_number())
      o += "<tr><th>FLS-style score</th><td>" + html_num(sc["fls_raw"], 1) + " s (normalised " +
           html_num(sc["fls_normalized"], 1) + ")</td></tr>\n";
  }
  o += "<tr><th>Device / engine</th><td>" + html_text(s["device"]) + " / " + html_text(s["engine_version"]) +
       "</td></tr>\n";
  o += "</table>\n";

  if (!m["steps"].items().empty()) {
    o += "<h2>Steps</h2>\n<table class=\"steps\"><tr><th>#</th><th>Step</th><th>Start (s)</th><th>Time (s)</th>"
         "<th>Status</th></tr>\n";
    for (const auto& st : m["steps"].items())
      o += "<tr><td>" + html_num(st["order"], 0) + "</td><td>" + html_text(st["name"]) + "</td><td class=\"n\">" +
           html_num(st["t_start"], 1) + "</td><td class=\"n\">" + html_num(st["duration_s"], 1) + "</td><td>" +
           (st["completed"].as_bool() ? "done" : "<span class=\"fail\">not completed</span>") + "</td></tr>\n";
    o += "</table>\n";
  }

  // plots from the stored samples
  auto info = store.session(id);
  if (!info) return info.error();
  MetricSettings settings;
  if (auto js = json::parse(info->metric_settings_json, "metric settings"))
    if (auto st = settings_from_json(*js)) settings = *st;
  auto samples = store.samples(id);
  if (!samples) return samples.error();
  const Value& path = m["path"];

  o += "<h2>Tool path</h2>\n";
  o += scene_views(*info, path, *samples, request);
  std::vector<Plot> views;
  for (const auto& v : path["views"].items()) {
    Plot p{"Tool path " + v["title"].as_string(), v["axes"].items()[0].as_string() + " (m)",
           v["axes"].items()[1].as_string() + " (m)", {}, {}, {}, true};
    p.x_range = range_of(v["x_range"]);
    p.y_range = range_of(v["y_range"]);
    p.scale_bar = true;
    p.width = kPathPlotWidth;
    p.height = kPathPlotHeight;
    p.css_class = "plot path";
    views.push_back(std::move(p));
  }
  Plot speed{"Tip speed", "time (s)", "speed (m/s)", {}, {}, {}, false};
  Plot force{"Tissue force on the tip (and sent to the device)", "time (s)", "|F| (N)", {}, {}, {}, false};
  const auto n_inst = static_cast<int>(path["instruments"].items().size());
  for (int i = 0; i < n_inst; ++i) {
    const auto s1 = instrument_samples(*samples, i);
    const std::string name = path["instruments"].items()[static_cast<std::size_t>(i)]["name"].as_string();
    const std::string color = kSeriesColors[i % 8];
    Series v{name, color, {}, {}}, f{name, color, {}, {}};
    Series fd{name + " (sent to the device)", kSeriesColors[(i + 4) % 8], {}, {}};
    const auto sp = tip_speed(s1);
    for (std::size_t k = 0; k < s1.size(); ++k) {
      v.x.push_back(s1[k].t);
      v.y.push_back(sp[k]);
      f.x.push_back(s1[k].t);
      f.y.push_back(force_magnitude(s1[k]));
      fd.x.push_back(s1[k].t);
      fd.y.push_back(device_force_magnitude(s1[k]));
    }
    for (auto& view : views) {
      const auto& axes = view.x_label;  // "x (m)": the axis letter first
      const int a = axes[0] - 'x', b = view.y_label[0] - 'x';
      Series p{name, color, {}, {}};
      for (const auto& q : s1) {
        p.x.push_back(q.pos[a]);
        p.y.push_back(q.pos[b]);
      }
      decimate_stride(p.x, p.y, kMaxPlotPoints);
      view.series.push_back(std::move(p));
    }
    decimate_keep_peaks(v.x, v.y, kMaxPlotPoints);
    decimate_keep_peaks(f.x, f.y, kMaxPlotPoints);
    decimate_keep_peaks(fd.x, fd.y, kMaxPlotPoints);
    speed.series.push_back(std::move(v));
    force.series.push_back(std::move(f));
    force.series.push_back(std::move(fd));
  }
  char label[64];
  std::snprintf(label, sizeof label, "moving > %.3g m/s", settings.move_speed);
  speed.hlines.push_back({settings.move_speed, label, "#e67e22"});
  std::snprintf(label, sizeof label, "threshold %.3g N", settings.force_threshold);
  force.hlines.push_back({settings.force_threshold, label, "#c0392b"});
  o += "<div class=\"plots\">\n";
  for (const Plot& p : views) o += render_svg(p);
  o += "</div>\n<h2>Speed and force</h2>\n<div class=\"plots\">\n" + render_svg(speed) + render_svg(force) + "</div>\n";

  o += "<h2>Metrics</h2>\n<table class=\"metrics\"><tr><th>Metric</th><th>Instrument</th><th>Value</th><th>Unit</th>"
       "<th>Benchmark</th><th>Tolerance</th><th>z</th><th>Score</th><th>Expert level</th></tr>\n";
  for (const auto& x : m["metrics"].items()) {
    const bool rated = x["expert_level"].kind() == Value::Kind::Bool;
    o += "<tr><td>" + html_text(x["name"]) + "</td><td>" + html_text(x["instrument_name"]) + "</td><td class=\"n\">" +
         html_num(x["value"], 4) + "</td><td>" + html_text(x["unit"]) + "</td><td class=\"n\">" +
         html_num(x["benchmark"], 3) + "</td><td class=\"n\">" + html_num(x["tolerance"], 3) + "</td><td class=\"n\">" +
         html_num(x["z"], 2) + "</td><td class=\"n\">" + html_num(x["score"], 0) + "</td>" +
         (rated ? (x["expert_level"].as_bool() ? "<td class=\"expert\">yes</td>" : "<td class=\"off\">no</td>")
                : "<td></td>") +
         "</tr>\n";
  }
  o += "</table>\n";

  o += "<h2>Events (" + std::to_string(m["events"].items().size()) +
       ")</h2>\n<table class=\"events\"><tr><th>t (s)</th><th>Type</th><th>Details</th></tr>\n";
  for (const auto& e : m["events"].items())
    o += "<tr><td class=\"n\">" + html_num(e["t"], 3) + "</td><td>" + html_text(e["type"]) + "</td><td>" +
         html_escape(e["payload"].dump()) + "</td></tr>\n";
  o += "</table>\n</body>\n</html>\n";
  return o;
}

}  // namespace

Result<std::string> html_report(Store& store, const Value& model, const ReportRequest& request) {
  const std::string kind = model["report"].as_string();
  if (kind == "session") return session_html(store, model, request);
  if (kind == "trainee") return trainee_html(model);
  return cohort_html(model);
}

}  // namespace trocar::metrics::detail
