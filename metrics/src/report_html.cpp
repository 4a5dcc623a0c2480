// HTML reports: one self-contained page per report, with SVG plots generated here (svg_plot.cpp).
#include <cmath>
#include <cstdio>

#include "report_internal.h"
#include "svg_plot.h"
#include "trocar/metrics/metrics.h"
#include "trocar/metrics/report.h"

namespace trocar::metrics::detail {

using json::Value;

namespace {

const char* const kColors[] = {"#1f77b4", "#ff7f0e", "#2ca02c", "#9467bd", "#8c564b", "#e377c2", "#17becf", "#7f7f7f"};
constexpr std::size_t kMaxPlotPoints = 1500;

std::string num(const Value& v, int decimals = 3) {
  if (!v.is_number()) return "&ndash;";
  char buf[48];
  std::snprintf(buf, sizeof buf, "%.*f", decimals, v.as_number());
  return buf;
}

std::string esc(const Value& v) { return html_escape(v.is_string() ? v.as_string() : v.dump()); }

std::string page_head(const std::string& title) {
  return "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n<title>" + html_escape(title) +
         "</title>\n<style>\n"
         "body{font-family:sans-serif;margin:24px;color:#222;max-width:1140px}\n"
         "h1{font-size:22px}h2{font-size:17px;margin-top:28px;border-bottom:1px solid #ddd}\n"
         "table{border-collapse:collapse;font-size:13px}td,th{padding:3px 8px;border-bottom:1px solid #eee;text-align:left}\n"
         "th{background:#f4f4f4}td.n{text-align:right;font-variant-numeric:tabular-nums}\n"
         ".pass{color:#1a7f37;font-weight:bold}.fail{color:#c0392b;font-weight:bold}\n"
         ".plots{display:flex;flex-wrap:wrap;gap:12px}svg.plot{border:1px solid #ddd}\n"
         "</style>\n</head>\n<body>\n";
}

Result<std::string> session_html(Store& store, const Value& m) {
  const Value& s = m["session"];
  const auto id = static_cast<std::int64_t>(s["id"].as_number());
  std::string o = page_head("Trocar session " + std::to_string(id) + " - " + s["trainee"].as_string());
  o += "<h1>Session " + std::to_string(id) + ": " + esc(s["trainee"]) + " &middot; " + esc(s["scenario"]) + " " +
       esc(s["scenario_version"]) + "</h1>\n";
  const Value& sc = m["score"];
  o += "<table class=\"summary\">\n";
  o += "<tr><th>Started</th><td>" + esc(s["start_utc"]) + "</td></tr>\n";
  o += "<tr><th>Duration</th><td>" + num(s["duration_s"], 1) + " s</td></tr>\n";
  o += "<tr><th>Outcome</th><td>" + esc(s["outcome"]) +
       (s["abort_reason"].as_string().empty() ? "" : " (" + esc(s["abort_reason"]) + ")") + "</td></tr>\n";
  if (sc.is_object()) {
    const bool pass = sc["passed"].as_bool();
    o += "<tr><th>Score</th><td><span id=\"score\" class=\"" + std::string(pass ? "pass" : "fail") + "\">" +
         num(sc["score"], 1) + " / 100 " + (pass ? "PASS" : "FAIL") + "</span>";
    if (sc["critical_failure"].as_bool()) o += " &mdash; critical error: " + esc(sc["critical_reason"]);
    o += "</td></tr>\n";
    if (sc["fls_raw"].is_number())
      o += "<tr><th>FLS-style score</th><td>" + num(sc["fls_raw"], 1) + " s (normalised " + num(sc["fls_normalized"], 1) +
           ")</td></tr>\n";
  }
  o += "<tr><th>Device / engine</th><td>" + esc(s["device"]) + " / " + esc(s["engine_version"]) + "</td></tr>\n";
  o += "</table>\n";

  if (!m["steps"].items().empty()) {
    o += "<h2>Steps</h2>\n<table class=\"steps\"><tr><th>#</th><th>Step</th><th>Start (s)</th><th>Time (s)</th><th>Status</th></tr>\n";
    for (const auto& st : m["steps"].items())
      o += "<tr><td>" + num(st["order"], 0) + "</td><td>" + esc(st["name"]) + "</td><td class=\"n\">" + num(st["t_start"], 1) +
           "</td><td class=\"n\">" + num(st["duration_s"], 1) + "</td><td>" +
           (st["completed"].as_bool() ? "done" : "<span class=\"fail\">not completed</span>") + "</td></tr>\n";
    o += "</table>\n";
  }

  std::string metrics_table = "<h2>Metrics</h2>\n<table class=\"metrics\"><tr><th>Metric</th><th>Instrument</th><th>Value</th><th>Unit</th>"
       "<th>Benchmark</th><th>Tolerance</th><th>Score</th></tr>\n";
  for (const auto& x : m["metrics"].items())
    metrics_table += "<tr><td>" + esc(x["name"]) + "</td><td>" + esc(x["instrument_name"]) + "</td><td class=\"n\">" + num(x["value"], 4) +
         "</td><td>" + esc(x["unit"]) + "</td><td class=\"n\">" + num(x["benchmark"], 3) + "</td><td class=\"n\">" +
         num(x["tolerance"], 3) + "</td><td class=\"n\">" + num(x["score"], 0) + "</td></tr>\n";
  metrics_table += "</table>\n";

  // plots from the stored samples
  auto info = store.session(id);
  if (!info) return info.error();
  MetricSettings settings;
  if (auto js = json::parse(info->metric_settings_json, "metric settings"))
    if (auto st = settings_from_json(*js)) settings = *st;
  auto samples = store.samples(id);
  if (!samples) return samples.error();
  int n_inst = static_cast<int>(info->instruments.size());
  for (const auto& x : *samples) n_inst = std::max(n_inst, x.instrument + 1);

  Plot xy{"Tool paths, top view (x-y)", "x (m)", "y (m)", {}, {}, true};
  Plot xz{"Tool paths, front view (x-z)", "x (m)", "z (m)", {}, {}, true};
  Plot speed{"Tip speed", "time (s)", "speed (m/s)", {}, {}, false};
  Plot force{"Tissue force on the tip (and sent to the device)", "time (s)", "|F| (N)", {}, {}, false};
  for (int i = 0; i < n_inst; ++i) {
    const auto s1 = instrument_samples(*samples, i);
    const std::string name = i < static_cast<int>(info->instruments.size()) ? info->instruments[static_cast<std::size_t>(i)]
                                                                              : "instrument " + std::to_string(i);
    const std::string color = kColors[i % 8];
    Series a{name, color, {}, {}}, b{name, color, {}, {}}, v{name, color, {}, {}}, f{name, color, {}, {}};
    Series fd{name + " (sent to the device)", kColors[(i + 4) % 8], {}, {}};
    const auto sp = tip_speed(s1);
    for (std::size_t k = 0; k < s1.size(); ++k) {
      a.x.push_back(s1[k].pos[0]);
      a.y.push_back(s1[k].pos[1]);
      b.x.push_back(s1[k].pos[0]);
      b.y.push_back(s1[k].pos[2]);
      v.x.push_back(s1[k].t);
      v.y.push_back(sp[k]);
      f.x.push_back(s1[k].t);
      f.y.push_back(force_magnitude(s1[k]));
      fd.x.push_back(s1[k].t);
      fd.y.push_back(device_force_magnitude(s1[k]));
    }
    decimate_stride(a.x, a.y, kMaxPlotPoints);
    decimate_stride(b.x, b.y, kMaxPlotPoints);
    decimate_keep_peaks(v.x, v.y, kMaxPlotPoints);
    decimate_keep_peaks(f.x, f.y, kMaxPlotPoints);
    decimate_keep_peaks(fd.x, fd.y, kMaxPlotPoints);
    xy.series.push_back(std::move(a));
    xz.series.push_back(std::move(b));
    speed.series.push_back(std::move(v));
    force.series.push_back(std::move(f));
    force.series.push_back(std::move(fd));
  }
  char label[64];
  std::snprintf(label, sizeof label, "moving > %.3g m/s", settings.move_speed);
  speed.hlines.push_back({settings.move_speed, label, "#e67e22"});
  std::snprintf(label, sizeof label, "threshold %.3g N", settings.force_threshold);
  force.hlines.push_back({settings.force_threshold, label, "#c0392b"});
  o += "<h2>Tool motion and forces</h2>\n<div class=\"plots\">\n";
  for (Plot* p : {&xy, &xz, &speed, &force}) o += render_svg(*p);
  o += "</div>\n";
  o += metrics_table;

  o += "<h2>Events (" + std::to_string(m["events"].items().size()) + ")</h2>\n<table class=\"events\"><tr><th>t (s)</th>"
       "<th>Type</th><th>Details</th></tr>\n";
  for (const auto& e : m["events"].items())
    o += "<tr><td class=\"n\">" + num(e["t"], 3) + "</td><td>" + esc(e["type"]) + "</td><td>" + html_escape(e["payload"].dump()) +
         "</td></tr>\n";
  o += "</table>\n</body>\n</html>\n";
  return o;
}

std::string trainee_html(const Value& m) {
  std::string o = page_head("Trocar trainee " + m["trainee"].as_string());
  o += "<h1>Trainee " + esc(m["trainee"]) + "</h1>\n";
  // learning curves are read by attempt: x is the n-th scored session of that scenario
  Plot hist{"Score history", "attempt (scored sessions of the scenario, in time order)", "score (0-100)", {}, {}, false};
  int c = 0;
  for (const auto& curve : m["learning_curves"].items()) {
    Series s{curve["scenario"].as_string(), kColors[c++ % 8], {}, {}, true};
    for (const auto& p : curve["points"].items()) {
      s.x.push_back(static_cast<double>(s.x.size() + 1));
      s.y.push_back(p["score"].as_number());
    }
    hist.series.push_back(std::move(s));
  }
  hist.width = 760;
  o += "<h2>Learning curve</h2>\n<div class=\"plots\">\n" + render_svg(hist) + "</div>\n";
  o += "<h2>Sessions</h2>\n<table class=\"sessions\"><tr><th>Session</th><th>Started</th><th>Scenario</th><th>Outcome</th>"
       "<th>Duration (s)</th><th>Score</th><th>Result</th></tr>\n";
  for (const auto& s : m["sessions"].items()) {
    const bool scored = s["passed"].kind() == Value::Kind::Bool;
    o += "<tr><td>" + num(s["id"], 0) + "</td><td>" + esc(s["start_utc"]) + "</td><td>" + esc(s["scenario"]) + "</td><td>" +
         esc(s["outcome"]) + "</td><td class=\"n\">" + num(s["duration_s"], 1) + "</td><td class=\"n\">" + num(s["score"], 1) +
         "</td><td>" + (scored ? (s["passed"].as_bool() ? "<span class=\"pass\">pass</span>" : "<span class=\"fail\">fail</span>") : "") +
         "</td></tr>\n";
  }
  o += "</table>\n</body>\n</html>\n";
  return o;
}

std::string cohort_html(const Value& m) {
  std::string o = page_head("Trocar cohort report");
  o += "<h1>Cohort</h1>\n";
  for (const auto& sc : m["scenarios"].items()) {
    o += "<h2>" + esc(sc["scenario"]) + "</h2>\n<table class=\"cohort\"><tr><th>Trainee</th><th>Sessions</th><th>Completed</th>"
         "<th>Passed</th><th>Best</th><th>Last</th><th>Mean</th><th>Best time (s)</th></tr>\n";
    Plot bars{"Best score per trainee: " + sc["scenario"].as_string(), "trainee (index)", "best score", {}, {}, false};
    Series best{"best score", "#1f77b4", {}, {}, true};
    int k = 0;
    for (const auto& r : sc["trainees"].items()) {
      o += "<tr><td>" + esc(r["trainee"]) + "</td><td class=\"n\">" + num(r["sessions"], 0) + "</td><td class=\"n\">" +
           num(r["completed"], 0) + "</td><td class=\"n\">" + num(r["passed"], 0) + "</td><td class=\"n\">" +
           num(r["best_score"], 1) + "</td><td class=\"n\">" + num(r["last_score"], 1) + "</td><td class=\"n\">" +
           num(r["mean_score"], 1) + "</td><td class=\"n\">" + num(r["best_time_s"], 1) + "</td></tr>\n";
      ++k;
      if (r["best_score"].is_number()) {
        best.x.push_back(k);
        best.y.push_back(r["best_score"].as_number());
      }
    }
    o += "</table>\n";
    bars.series.push_back(std::move(best));
    o += "<div class=\"plots\">\n" + render_svg(bars) + "</div>\n";
  }
  o += "</body>\n</html>\n";
  return o;
}

}  // namespace

Result<std::string> html_report(Store& store, const Value& model) {
  const std::string kind = model["report"].as_string();
  if (kind == "session") return session_html(store, model);
  if (kind == "trainee") return trainee_html(model);
  return cohort_html(model);
}

}  // namespace trocar::metrics::detail
