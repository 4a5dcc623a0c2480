// HTML trainee and cohort pages: learning curves (total and per metric) with the pass line, the
// expert band and the proficiency level, attempts to proficiency, the z-score table, and the cohort
// comparison with named trainees.
#include <algorithm>
#include <cstdio>

#include "report_internal.h"
#include "svg_plot.h"

namespace trocar::metrics::detail {

using json::Value;

namespace {

constexpr const char* kExpertGreen = "#2ca02c";
constexpr const char* kOffRed = "#d62728";
constexpr const char* kPassBlue = "#1f4e9c";

std::string g(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.4g", v);
  return buf;
}

Range attempts_range(std::size_t n) { return {0.5, static_cast<double>(n) + 0.5}; }

std::string metric_plot(const Value& x, std::size_t attempts) {
  const std::string unit = x["unit"].as_string();
  Plot p{x["key"].as_string(), "attempt", unit.empty() || unit == "1" ? "value" : "value (" + unit + ")", {}, {}, {},
         false};
  p.width = 360;
  p.height = 240;
  p.css_class = "plot metric";
  p.x_range = attempts_range(attempts);
  p.integer_x = true;
  p.y_range = Range{x["y_range"].items()[0].as_number(), x["y_range"].items()[1].as_number()};
  if (x["expert_band"].is_array())
    p.bands.push_back({x["expert_band"].items()[0].as_number(), x["expert_band"].items()[1].as_number(),
                       "expert median \u00b1 spread", kExpertGreen});
  const bool cohort = x["z_band"].is_number();
  p.hlines.push_back({x["proficiency_level"].as_number(),
                      cohort ? "proficiency level (z = " + g(x["z_band"].as_number()) + ")"
                             : "benchmark (" + std::string(x["direction"].as_string() == "lower" ? "at or below" : "at or above") + ")",
                      kPassBlue});
  // no legend: the page's note says what the colours mean
  Series all{"", "#555", {}, {}}, ok{"", kExpertGreen, {}, {}, true, false}, off{"", kOffRed, {}, {}, true, false};
  for (const auto& pt : x["points"].items()) {
    if (!pt["value"].is_number()) continue;
    const double a = pt["attempt"].as_number(), v = pt["value"].as_number();
    all.x.push_back(a);
    all.y.push_back(v);
    Series& s = pt["expert_level"].as_bool() ? ok : off;
    s.x.push_back(a);
    s.y.push_back(v);
  }
  p.series = {all, ok, off};
  return render_svg(p);
}

// one row per metric, one column per attempt (attempts are fewer than metrics in a curriculum's
// early weeks, and the table scrolls sideways when they are not)
std::string z_table(const Value& c) {
  const auto& attempts = c["attempt_list"].items();
  std::string o = "<div style=\"overflow-x:auto\"><table class=\"zscores\"><tr><th>Metric</th><th>Proficiency level</th>";
  for (const auto& a : attempts) o += "<th class=\"n\">#" + html_num(a["attempt"], 0) + "</th>";
  o += "</tr>\n<tr><td>session</td><td></td>";
  for (const auto& a : attempts) o += "<td class=\"n\">" + html_num(a["session"], 0) + "</td>";
  o += "</tr>\n<tr><td>outcome</td><td></td>";
  for (const auto& a : attempts) o += "<td>" + html_text(a["outcome"]) + "</td>";
  o += "</tr>\n<tr><td>total score</td><td>pass mark " + html_num(c["pass_score"], 0) + "</td>";
  for (const auto& a : attempts) o += "<td class=\"n\">" + html_num(a["score"], 1) + "</td>";
  o += "</tr>\n";
  for (const auto& x : c["metrics"].items()) {
    const std::string unit = x["unit"].as_string();
    o += "<tr><td>" + html_text(x["key"]) + (unit.empty() ? "" : " (" + html_escape(unit) + ")") + "</td><td>" +
         (x["z_band"].is_number() ? "z &le; " + html_num(x["z_band"], 1)
                                  : (x["direction"].as_string() == "lower" ? "&le; " : "&ge; ") +
                                        html_num(x["proficiency_level"], 3)) +
         "</td>";
    for (const auto& pt : x["points"].items()) {
      // cohort metrics show z; absolute ones their value
      const std::string cell = pt["z"].is_number() ? html_num(pt["z"], 2) : html_num(pt["value"], 3);
      o += std::string("<td class=\"n ") + (pt["expert_level"].as_bool() ? "expert" : "off") + "\">" + cell + "</td>";
    }
    o += "</tr>\n";
  }
  o += "<tr><th>proficient</th><td>all weighted metrics</td>";
  for (const auto& a : attempts)
    o += a["proficient"].as_bool() ? "<td class=\"expert\">yes</td>" : "<td class=\"off\">no</td>";
  return o + "</tr>\n</table></div>\n";
}

}  // namespace

std::string trainee_html(const Value& m) {
  std::string o = page_head("Trocar trainee " + m["trainee"].as_string());
  o += "<h1>Trainee " + html_text(m["trainee"]) + "</h1>\n";
  for (const auto& c : m["learning_curves"].items()) {
    const auto n = static_cast<std::size_t>(c["attempts"].as_number());
    o += "<h2>" + html_text(c["scenario"]) + "</h2>\n";
    const Value& prof = c["proficiency"];
    o += "<p class=\"proficiency\" id=\"proficiency-" + html_text(c["scenario"]) + "\"><b>Attempts to proficiency: " +
         (prof["attempts_to_proficiency"].is_number()
              ? html_num(prof["attempts_to_proficiency"], 0) + "</b> (proficient from session " +
                    html_num(prof["reached_at_session"], 0) + ")"
              : std::string("not yet</b>")) +
         " &mdash; " + std::to_string(n) + " attempt" + (n == 1 ? "" : "s") + "; criterion: " +
         html_text(prof["criterion"]) + ".</p>\n";
    if (!c["note"].as_string().empty()) o += "<p class=\"note\">Note: " + html_text(c["note"]) + ".</p>\n";
    // the total score is read by attempt on a fixed 0-100 axis with the pass mark
    Plot total{"Total score", "attempt (sessions of the scenario, in time order)", "score (0-100)", {}, {}, {}, false};
    total.width = 760;
    total.x_range = attempts_range(n);
    total.y_range = Range{0, 100};
    total.integer_x = true;
    if (c["pass_score"].is_number())
      total.hlines.push_back({c["pass_score"].as_number(), "pass mark " + html_num(c["pass_score"], 0), kPassBlue});
    Series s{"score", kSeriesColors[0], {}, {}, true};
    for (const auto& p : c["points"].items()) {
      if (!p["attempt"].is_number()) continue;
      s.x.push_back(p["attempt"].as_number());
      s.y.push_back(p["score"].as_number());
    }
    total.series.push_back(std::move(s));
    o += "<h3>Learning curve</h3>\n<div class=\"plots\">\n" + render_svg(total) + "</div>\n";
    if (!c["metrics"].items().empty()) {
      o += "<h3>Per metric</h3>\n<p class=\"note\">Shaded: the expert cohort's median &plusmn; spread; dashed: the "
           "proficiency level (the metric still scores 100 on its side of it). Green points are at expert level.</p>\n"
           "<div class=\"plots\">\n";
      for (const auto& x : c["metrics"].items()) o += metric_plot(x, n);
      o += "</div>\n<h3>z-scores against the expert cohort</h3>\n<p class=\"note\">z = (value &minus; expert median) / "
           "spread, signed so that z &gt; 0 is worse; metrics with absolute benchmarks show their value.</p>\n" +
           z_table(c);
    }
  }
  o += "<h2>Sessions</h2>\n<table class=\"sessions\"><tr><th>Session</th><th>Started</th><th>Scenario</th><th>Outcome</th>"
       "<th>Duration (s)</th><th>Score</th><th>Result</th></tr>\n";
  for (const auto& s : m["sessions"].items()) {
    const bool scored = s["passed"].kind() == Value::Kind::Bool;
    o += "<tr><td>" + html_num(s["id"], 0) + "</td><td>" + html_text(s["start_utc"]) + "</td><td>" +
         html_text(s["scenario"]) + "</td><td>" + html_text(s["outcome"]) + "</td><td class=\"n\">" +
         html_num(s["duration_s"], 1) + "</td><td class=\"n\">" + html_num(s["score"], 1) + "</td><td>" +
         (scored ? (s["passed"].as_bool() ? "<span class=\"pass\">pass</span>" : "<span class=\"fail\">fail</span>") : "") +
         "</td></tr>\n";
  }
  o += "</table>\n</body>\n</html>\n";
  return o;
}

std::string cohort_html(const Value& m) {
  std::string o = page_head("Trocar cohort report");
  o += "<h1>Cohort</h1>\n";
  for (const auto& sc : m["scenarios"].items()) {
    o += "<h2>" + html_text(sc["scenario"]) + "</h2>\n<table class=\"cohort\"><tr><th>Trainee</th><th>Sessions</th>"
         "<th>Completed</th><th>Passed</th><th>Best</th><th>Last</th><th>Mean</th><th>Best time (s)</th>"
         "<th>Attempts to proficiency</th></tr>\n";
    Plot cmp{"Scores per trainee: " + sc["scenario"].as_string(), "trainee", "score (0-100)", {}, {}, {}, false};
    cmp.width = 760;
    cmp.height = 340;
    cmp.y_range = Range{0, 100};
    if (sc["pass_score"].is_number())
      cmp.hlines.push_back({sc["pass_score"].as_number(), "pass mark " + html_num(sc["pass_score"], 0), kPassBlue});
    Series best{"best score", kSeriesColors[0], {}, {}, false, true, true};
    Series every{"every scored attempt", "#333", {}, {}, true, false};
    int k = 0;
    for (const auto& r : sc["trainees"].items()) {
      o += "<tr><td>" + html_text(r["trainee"]) + "</td><td class=\"n\">" + html_num(r["sessions"], 0) +
           "</td><td class=\"n\">" + html_num(r["completed"], 0) + "</td><td class=\"n\">" + html_num(r["passed"], 0) +
           "</td><td class=\"n\">" + html_num(r["best_score"], 1) + "</td><td class=\"n\">" +
           html_num(r["last_score"], 1) + "</td><td class=\"n\">" + html_num(r["mean_score"], 1) +
           "</td><td class=\"n\">" + html_num(r["best_time_s"], 1) + "</td><td class=\"n\">" +
           (r["attempts_to_proficiency"].is_number() ? html_num(r["attempts_to_proficiency"], 0) : std::string("not yet")) +
           "</td></tr>\n";
      ++k;
      cmp.x_categories.push_back(r["trainee"].as_string());
      if (r["best_score"].is_number()) {
        best.x.push_back(k);
        best.y.push_back(r["best_score"].as_number());
      }
      for (const auto& s : r["scores"].items()) {
        every.x.push_back(k);
        every.y.push_back(s["score"].as_number());
      }
    }
    o += "</table>\n";
    cmp.series.push_back(std::move(best));
    cmp.series.push_back(std::move(every));
    // attempts to proficiency: trainees not yet proficient get no bar (and "not yet" in the table)
    Plot atp{"Attempts to proficiency: " + sc["scenario"].as_string(), "trainee", "attempts (sessions)", {}, {}, {}, false};
    atp.width = 360;
    atp.height = 340;
    atp.x_categories = cmp.x_categories;
    Series bars{"", kExpertGreen, {}, {}, false, true, true};
    double most = 2;
    for (std::size_t i = 0; i < sc["trainees"].items().size(); ++i) {
      const Value& r = sc["trainees"].items()[i];
      most = std::max(most, r["attempts"].as_number(0));
      if (!r["attempts_to_proficiency"].is_number()) continue;
      bars.x.push_back(static_cast<double>(i + 1));
      bars.y.push_back(r["attempts_to_proficiency"].as_number());
    }
    atp.y_range = Range{0, most + 1};
    atp.series.push_back(std::move(bars));
    o += "<div class=\"plots\">\n" + render_svg(cmp) + render_svg(atp) + "</div>\n";
  }
  o += "</body>\n</html>\n";
  return o;
}

}  // namespace trocar::metrics::detail
