// Educator reports on stored sessions with known metric values (issue [assess] point 6): per-metric
// learning curves with the expert band and proficiency level, z-scores, attempts to proficiency,
// the cohort comparison, path views scaled to the path and drawn over a scene still, in JSON, CSV
// and HTML. The benchmarks are this file's own (not the shipped ones, which may be regenerated).
#include <catch2/catch.hpp>

#include <cmath>
#include <regex>

#include "../../metrics/src/report_internal.h"
#include "../../metrics/src/svg_overlay.h"
#include "../../metrics/src/svg_plot.h"
#include "temp_dir.h"
#include "trocar/metrics/report.h"

using namespace trocar::metrics;
using namespace trocar::metrics::test;

namespace {

bool contains(const std::string& s, const std::string& part) { return s.find(part) != std::string::npos; }

std::size_t count(const std::string& s, const std::string& part) {
  std::size_t n = 0;
  for (auto p = s.find(part); p != std::string::npos; p = s.find(part, p + 1)) ++n;
  return n;
}

// cohort benchmarks: total_time median 10 s, spread 1 s; path_length 0.2 m, spread 0.02 m;
// smoothness (higher is better) median -20, spread 2; all with the expert band z <= 2
ScoringRules cohort_rules() {
  ScoringRules r;
  MetricRule t{"total_time", -1, 10.0, 6.0, 1.0, Direction::LowerIsBetter};
  t.spread = 1.0;
  MetricRule p{"path_length", 0, 0.2, 6.0, 1.0, Direction::LowerIsBetter};
  p.spread = 0.02;
  MetricRule s{"smoothness_ldlj", 0, -20.0, 6.0, 1.0, Direction::HigherIsBetter};
  s.spread = 2.0;
  r.metrics = {t, p, s};
  r.pass_score = 70;
  return r;
}

struct Values {
  double time, path, smooth;
  std::string outcome = "completed";
};

// one stored session through the Store's own API: rules, metric values, outcome and its score
std::int64_t store_session(Store& store, const std::string& trainee, const Values& v, const ScoringRules& rules,
                           const std::vector<ToolSample>& samples = {}) {
  SessionDef def;
  def.trainee = trainee;
  def.scenario = "drill";
  def.instruments = {"grasper"};
  def.scoring_rules_json = to_json(rules).dump();
  auto id = store.begin_session(def);
  REQUIRE(id.ok());
  if (!samples.empty()) REQUIRE(store.append_sample_block(*id, samples.data(), samples.size()).ok());
  const std::vector<MetricValue> values = {{"total_time", -1, v.time, "s"},
                                           {"path_length", 0, v.path, "m"},
                                           {"smoothness_ldlj", 0, v.smooth, "1"}};
  REQUIRE(store.put_metrics(*id, values).ok());
  REQUIRE(store.end_session(*id, v.outcome, v.time).ok());
  REQUIRE(store.put_score(*id, score_session(rules, values, {}, v.time, v.outcome, v.outcome == "completed" ? 1.0 : 0.5)).ok());
  return *id;
}

json::Value model(Store& store, ReportRequest req) {
  req.format = ReportFormat::Json;
  auto text = make_report(store, req);
  REQUIRE(text.ok());
  auto m = json::parse(*text);
  REQUIRE(m.ok());
  return *m;
}

const json::Value& metric(const json::Value& curve, const std::string& key) {
  for (const auto& x : curve["metrics"].items())
    if (x["key"].as_string() == key) return x;
  FAIL("no metric " << key);
  static json::Value none;
  return none;
}

}  // namespace

TEST_CASE("attempts to proficiency: the second of the first two consecutive proficient attempts", "[report][proficiency]") {
  using detail::attempts_to_proficiency;
  CHECK_FALSE(attempts_to_proficiency({}).has_value());
  CHECK_FALSE(attempts_to_proficiency({true}).has_value());
  CHECK_FALSE(attempts_to_proficiency({true, false, true, false}).has_value());
  CHECK(attempts_to_proficiency({true, true}) == 2);
  CHECK(attempts_to_proficiency({false, true, false, true, true, true}) == 5);
  CHECK(attempts_to_proficiency({false, true, false}, 1) == 2);
  CHECK(attempts_to_proficiency({true, true, false, true, true, true}, 3) == 6);
}

TEST_CASE("per-metric learning curves, z-scores and attempts to proficiency on known sessions", "[report][proficiency]") {
  TempDir dir;
  auto store = Store::open(dir.file("s.db"));
  REQUIRE(store.ok());
  const ScoringRules rules = cohort_rules();
  // attempt: values -> z (time, path, smoothness) -> proficient?
  const std::vector<Values> attempts = {
      {16.0, 0.26, -26.0},              // 1: z 6, 3, 3: no
      {11.0, 0.21, -21.0},              // 2: z 1, 0.5, 0.5: yes
      {13.0, 0.21, -21.0},              // 3: time z 3: no
      {10.0, 0.20, -19.0},              // 4: z 0, 0, -0.5: yes
      {10.5, 0.20, -20.0, "failed"},    // 5: unfinished: no (breaks the run)
      {12.0, 0.24, -24.0},              // 6: z 2, 2, 2 (on the level): yes
      {9.0, 0.19, -18.0},               // 7: yes: proficient on attempts 6 and 7
  };
  std::vector<std::int64_t> ids;
  for (const auto& v : attempts) ids.push_back(store_session(*store, "ann", v, rules));
  store_session(*store, "bob <script>", {30.0, 0.5, -40.0}, rules);

  ReportRequest req;
  req.trainee = "ann";
  const json::Value m = model(*store, req);
  const json::Value& c = m["learning_curves"].items().at(0);
  CHECK(c["attempts"].as_number() == 7);
  CHECK(c["pass_score"].as_number() == 70);
  CHECK(c["note"].as_string().empty());
  const json::Value& prof = c["proficiency"];
  CHECK(prof["attempts_to_proficiency"].as_number() == 7);
  CHECK(prof["status"].as_string() == "proficient");
  CHECK(prof["reached_at_session"].as_number() == ids[6]);
  const std::vector<bool> expected = {false, true, false, true, false, true, true};
  for (std::size_t i = 0; i < expected.size(); ++i) {
    INFO("attempt " << i + 1);
    CHECK(c["attempt_list"].items()[i]["proficient"].as_bool() == expected[i]);
    CHECK(c["attempt_list"].items()[i]["attempt"].as_number() == static_cast<double>(i + 1));
  }

  const json::Value& time = metric(c, "total_time");
  CHECK(time["kind"].as_string() == "cohort");
  CHECK(time["unit"].as_string() == "s");
  CHECK(time["expert_median"].as_number() == 10.0);
  CHECK(time["expert_band"].items()[0].as_number() == 9.0);
  CHECK(time["expert_band"].items()[1].as_number() == 11.0);
  CHECK(time["proficiency_level"].as_number() == 12.0);  // median + 2 spreads
  const double tz[] = {6, 1, 3, 0, 0.5, 2, -1};
  for (std::size_t i = 0; i < 7; ++i) CHECK(time["points"].items()[i]["z"].as_number() == Approx(tz[i]).margin(1e-12));
  // the failed attempt's time is within the band but earns no credit: not at expert level
  CHECK_FALSE(time["points"].items()[4]["expert_level"].as_bool());
  CHECK(time["points"].items()[5]["expert_level"].as_bool());  // exactly on the level still scores 100
  // y range: values 9..16, band 9..11, level 12 -> [9, 16] padded by 5 % of 7
  CHECK(time["y_range"].items()[0].as_number() == Approx(8.65));
  CHECK(time["y_range"].items()[1].as_number() == Approx(16.35));

  const json::Value& smooth = metric(c, "smoothness_ldlj@grasper");
  CHECK(smooth["direction"].as_string() == "higher");
  CHECK(smooth["proficiency_level"].as_number() == -24.0);  // median - 2 spreads: higher is better
  CHECK(smooth["points"].items()[0]["z"].as_number() == Approx(3.0));
  CHECK(smooth["points"].items()[3]["z"].as_number() == Approx(-0.5));
  CHECK(metric(c, "path_length@grasper")["points"].items()[0]["z"].as_number() == Approx(3.0));

  // CSV: one total row and three metric rows per attempt and the proficiency row
  req.format = ReportFormat::Csv;
  const std::string csv = make_report(*store, req).value();
  CHECK(csv.rfind("trainee,scenario,kind,attempt,session,start_utc,outcome,metric,instrument,unit,value,z,", 0) == 0);
  CHECK(count(csv, "\nann,drill,total,") == 7);
  CHECK(count(csv, "\nann,drill,metric,") == 21);
  CHECK(contains(csv, "ann,drill,proficiency,7," + std::to_string(ids[6]) + ",,proficient,"));
  CHECK(contains(csv, ",metric,1," + std::to_string(ids[0]) + ","));
  CHECK(contains(csv, ",total_time,all,s,16,6,false,10,1,12,"));

  // HTML: total curve on 0-100 with the pass mark, one plot per metric with its band and level, z table
  req.format = ReportFormat::Html;
  const std::string html = make_report(*store, req).value();
  CHECK(count(html, "<svg") == 4);
  CHECK(contains(html, "data-y0=\"0\" data-y1=\"100\""));
  CHECK(contains(html, "pass mark 70"));
  CHECK(count(html, "class=\"band\"") == 3);
  CHECK(contains(html, "proficiency level (z = 2)"));
  CHECK(contains(html, "data-y0=\"8.65\" data-y1=\"16.35\""));
  CHECK(contains(html, "Attempts to proficiency: 7</b>"));
  CHECK(contains(html, "<td class=\"n off\">6.00</td>"));
  CHECK(contains(html, "<td class=\"n expert\">-1.00</td>"));

  // one session: "not yet"; the cohort names both trainees (escaped) on the comparison's axis
  req.trainee = "bob <script>";
  req.format = ReportFormat::Json;
  const json::Value b = model(*store, req);
  CHECK(b["learning_curves"].items()[0]["proficiency"]["status"].as_string() == "not yet");
  CHECK(b["learning_curves"].items()[0]["proficiency"]["attempts_to_proficiency"].is_null());
  req.trainee.reset();
  const json::Value cohort = model(*store, req);
  const auto& rows = cohort["scenarios"].items()[0]["trainees"].items();
  REQUIRE(rows.size() == 2);
  CHECK(rows[0]["attempts_to_proficiency"].as_number() == 7);
  CHECK(rows[0]["scores"].items().size() == 7);
  CHECK(rows[1]["proficiency"].as_string() == "not yet");
  req.format = ReportFormat::Html;
  const std::string ch = make_report(*store, req).value();
  CHECK_FALSE(contains(ch, "<script"));
  CHECK(contains(ch, "<text class=\"category\""));
  CHECK(contains(ch, ">bob &lt;script&gt;</text>"));
  CHECK(contains(ch, ">trainee</text>"));
  CHECK(contains(ch, ">score (0-100)</text>"));
  req.format = ReportFormat::Csv;
  CHECK(contains(make_report(*store, req).value(), "drill,ann,7,6,"));
}

TEST_CASE("reports say what is missing: no cohort benchmarks, no rules, an empty database", "[report][proficiency]") {
  TempDir dir;
  auto store = Store::open(dir.file("s.db"));
  REQUIRE(store.ok());
  ReportRequest req;
  auto empty = make_report(*store, req);
  REQUIRE_FALSE(empty.ok());
  CHECK(contains(empty.error().message(), "no sessions in this database"));

  ScoringRules absolute;
  absolute.metrics = {{"total_time", -1, 12.0, 6.0, 1.0, Direction::LowerIsBetter}};
  store_session(*store, "cy", {11.0, 0.2, -20}, absolute);
  store_session(*store, "cy", {12.5, 0.2, -20}, absolute);
  store_session(*store, "dee", {11.0, 0.2, -20}, ScoringRules{});
  req.trainee = "cy";
  const json::Value m = model(*store, req);
  const json::Value& c = m["learning_curves"].items()[0];
  CHECK(contains(c["note"].as_string(), "no z-scores"));
  const json::Value& t = metric(c, "total_time");
  CHECK(t["kind"].as_string() == "absolute");
  CHECK(t["expert_band"].is_null());
  CHECK(t["proficiency_level"].as_number() == 12.0);
  CHECK(t["points"].items()[0]["z"].is_null());
  CHECK(t["points"].items()[0]["expert_level"].as_bool());
  CHECK_FALSE(t["points"].items()[1]["expert_level"].as_bool());
  CHECK(c["proficiency"]["status"].as_string() == "not yet");
  req.format = ReportFormat::Text;
  CHECK(contains(make_report(*store, req).value(), "note: the benchmarks are absolute"));
  req.trainee = "dee";
  const json::Value d = model(*store, req);
  CHECK(contains(d["learning_curves"].items()[0]["note"].as_string(), "no scoring rules"));
  CHECK(d["learning_curves"].items()[0]["metrics"].items().empty());
  req.format = ReportFormat::Html;
  CHECK(contains(make_report(*store, req).value(), "no scoring rules"));
}

TEST_CASE("path views are scaled to the path with equal aspect and a scale bar", "[report][path]") {
  // a 10 cm straight path along x at y = 0, z = 0.05 (the shape the old views squashed to a line)
  std::vector<ToolSample> samples;
  for (int i = 0; i <= 100; ++i) {
    ToolSample s;
    s.t = 0.01 * i;
    s.pos[0] = static_cast<float>(0.001 * i);
    s.pos[2] = 0.05f;
    samples.push_back(s);
  }
  TempDir dir;
  auto store = Store::open(dir.file("s.db"));
  REQUIRE(store.ok());
  const auto id = store_session(*store, "ann", {11, 0.1, -20}, cohort_rules(), samples);
  ReportRequest req;
  req.session = id;
  const json::Value m = model(*store, req);
  const json::Value& path = m["path"];
  CHECK(path["min"].items()[0].as_number() == 0.0);
  CHECK(path["max"].items()[0].as_number() == Approx(0.1));
  const json::Value& above = path["views"].items()[0];
  CHECK(above["view"].as_string() == "above");
  // the plot area is 280 x 226 px; the 0.1 m extent plus 10 % each side is 0.12 m across, and y
  // gets the same metres per pixel: 0.12 / 280 * 226
  CHECK(above["x_range"].items()[0].as_number() == Approx(-0.01));
  CHECK(above["x_range"].items()[1].as_number() == Approx(0.11));
  CHECK(above["y_range"].items()[1].as_number() - above["y_range"].items()[0].as_number() ==
        Approx(0.12 / 280 * 226));
  CHECK(above["y_range"].items()[0].as_number() == Approx(-0.5 * 0.12 / 280 * 226));
  CHECK(above["scale_bar_m"].as_number() == Approx(0.02));
  // the side view (y-z) of this path is a point: it gets the 1 cm minimum window, not 1 um
  const json::Value& side = path["views"].items()[2];
  CHECK(side["y_range"].items()[1].as_number() - side["y_range"].items()[0].as_number() == Approx(0.01));

  // the z column and expert level of the session's metrics
  for (const auto& x : m["metrics"].items())
    if (x["name"].as_string() == "total_time") {
      CHECK(x["z"].as_number() == Approx(1.0));
      CHECK(x["expert_level"].as_bool());
    }

  // HTML without a renderer: plain views, said so; the polyline spans the frame's width
  req.format = ReportFormat::Html;
  req.no_stills_reason = "this build has no viewer";
  std::string html = make_report(*store, req).value();
  CHECK(contains(html, "No rendered scene under the path (this build has no viewer)"));
  CHECK(count(html, "class=\"scale-bar\" data-length-m=\"0.02\"") == 2);  // from above and the front
  std::smatch pm;
  REQUIRE(std::regex_search(html, pm, std::regex("Tool path from above[\\s\\S]*?class=\"series\"[^>]*points=\"([^\"]*)\"")));
  const std::string pts = pm[1];
  const double first_x = std::stod(pts.substr(0, pts.find(',')));
  const std::string last = pts.substr(pts.rfind(' ', pts.size() - 2) + 1);
  const double last_x = std::stod(last.substr(0, last.find(',')));
  // frame from x = 64 to 344 px over -0.01..0.11 m: the path covers 0..0.1 m = 87.3..320.7 px
  CHECK(first_x == Approx(64 + 280 * (0.01 / 0.12)).margin(0.1));
  CHECK(last_x == Approx(64 + 280 * (0.11 / 0.12)).margin(0.1));

  // with a still: the image is embedded and the path projected with its matrix
  SceneStill still;
  still.png = "fake PNG bytes";
  still.width = 480;
  still.height = 360;
  // orthographic, 1000 px per metre, world origin at pixel (100, 200), y up in the world
  still.world_to_pixel = {1000, 0, 0, 100, 0, -1000, 0, 200, 0, 0, 0, 1};
  still.caption = "test <scene>";
  int calls = 0;
  req.stills = [&](const SessionInfo& s, const StillRequest& r) -> trocar::Result<SceneStill> {
    ++calls;
    CHECK(s.id == id);
    if (r.view == StillRequest::View::Scope) return trocar::make_error("scope", "no scope in this test");
    // centred on the path's box, at least 8 cm across
    CHECK(r.centre[0] == Approx(0.05));
    CHECK(r.width_m >= 0.08);
    return still;
  };
  html = make_report(*store, req).value();
  CHECK(calls == 2);
  CHECK(contains(html, "href=\"data:image/png;base64," + detail::base64(still.png) + "\""));
  CHECK(contains(html, "test &lt;scene&gt;"));
  CHECK(contains(html, "through the scope: no image (scope: no scope in this test)"));
  CHECK(contains(html, "points=\"100.0,200.0 101.0,200.0 "));  // (0, 0, 0.05) and (1 mm, 0, 0.05)
  CHECK(contains(html, "<g class=\"scale-bar\" data-length-m=\"0.1\">"));  // 0.2 x 480 px at 1 mm/px
}

TEST_CASE("base64 and still projection", "[report][path]") {
  using detail::base64;
  CHECK(base64("").empty());
  CHECK(base64("f") == "Zg==");
  CHECK(base64("fo") == "Zm8=");
  CHECK(base64("foo") == "Zm9v");
  CHECK(base64("foob") == "Zm9vYg==");
  CHECK(base64("foobar") == "Zm9vYmFy");
  CHECK(base64(std::string("\xff\x00\x80", 3)) == "/wCA");
  double u, v;
  // a perspective matrix: w = z; points behind the camera (w <= 0) are not drawn
  const std::array<double, 12> persp = {100, 0, 0, 0, 0, 100, 0, 0, 0, 0, 1, 0};
  REQUIRE(detail::project(persp, {1, 2, 4}, &u, &v));
  CHECK(u == Approx(25));
  CHECK(v == Approx(50));
  CHECK_FALSE(detail::project(persp, {1, 2, -1}, &u, &v));
  CHECK(detail::metres_per_pixel(persp) == 0.0);
  CHECK(detail::metres_per_pixel({1000, 0, 0, 0, 0, -1000, 0, 0, 0, 0, 0, 1}) == Approx(0.001));
  CHECK(detail::nice_length(0.024) == Approx(0.02));
  CHECK(detail::length_text(0.02) == "2 cm");
  CHECK(detail::length_text(0.005) == "5 mm");
}
