// Reports: session, trainee and cohort in every format; the HTML page rendered by a real browser
// (headless Chromium); the `trocar report` command end to end.
#include <catch2/catch.hpp>
#include <sys/wait.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <regex>

#include "session_fixture.h"
#include "svg_dom.h"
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

std::string slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

// runs a shell command, returns its exit status and standard output
int run(const std::string& cmd, std::string& out) {
  out.clear();
  FILE* p = ::popen(cmd.c_str(), "r");
  if (!p) return -1;
  char buf[4096];
  std::size_t n;
  while ((n = std::fread(buf, 1, sizeof buf, p)) > 0) out.append(buf, n);
  const int st = ::pclose(p);
  return WIFEXITED(st) ? WEXITSTATUS(st) : -1;
}

struct Cohort {
  TempDir dir;
  std::string db = dir.file("cohort.db");
  std::vector<FixtureSession> sessions;
  Cohort() {
    // alice improves over three sessions; bob has one session with a critical error
    for (double sloppiness : {3.0, 2.0, 1.0}) sessions.push_back(record_fixture_session(db, "alice", sloppiness));
    sessions.push_back(record_fixture_session(db, "bob", 1.5, true));
  }
};

}  // namespace

TEST_CASE("session report: outcome, score, steps, metrics against benchmarks, events", "[report]") {
  Cohort c;
  for (const auto& s : c.sessions) REQUIRE(s.id > 0);
  auto store = Store::open(c.db);
  REQUIRE(store.ok());
  ReportRequest req;
  req.session = c.sessions[0].id;

  req.format = ReportFormat::Json;
  auto js = make_report(*store, req);
  REQUIRE(js.ok());
  auto m = json::parse(*js);
  REQUIRE(m.ok());
  CHECK((*m)["report"].as_string() == "session");
  CHECK((*m)["format_version"].as_number() == 1);
  CHECK((*m)["session"]["trainee"].as_string() == "alice");
  CHECK((*m)["session"]["outcome"].as_string() == "completed");
  CHECK((*m)["session"]["instruments"].items().size() == 2);
  REQUIRE((*m)["score"].is_object());
  const double score = (*m)["score"]["score"].as_number();
  CHECK(score == Approx(store->score(c.sessions[0].id).value()->score));
  CHECK((*m)["steps"].items().size() == 2);
  CHECK((*m)["steps"].items()[1]["name"].as_string() == "dissect");
  CHECK((*m)["events"].items().size() == 2);  // grasp and tissue damage
  CHECK((*m)["events"].items()[1]["payload"]["strain"].as_number() == 0.61);
  bool found_benchmark = false;
  for (const auto& x : (*m)["metrics"].items())
    if (x["name"].as_string() == "force_peak" && x["instrument"].as_number() == -1) {
      found_benchmark = x["benchmark"].as_number() == 2.5 && x["score"].is_number();
      CHECK(x["unit"].as_string() == "N");
      CHECK(x["instrument_name"].as_string() == "all");
    }
  CHECK(found_benchmark);

  req.format = ReportFormat::Text;
  auto text = make_report(*store, req);
  REQUIRE(text.ok());
  CHECK(contains(*text, "alice / tapp_inguinal"));
  CHECK(contains(*text, "outcome   completed"));
  CHECK(contains(*text, "dissect"));
  CHECK(contains(*text, "tissue_damage"));
  CHECK(contains(*text, "path_length [left grasper]"));

  req.format = ReportFormat::Csv;
  auto csv = make_report(*store, req);
  REQUIRE(csv.ok());
  CHECK(csv->rfind("session,kind,name,instrument,value,unit,benchmark,tolerance,weight,score,spread,z,expert_level\n", 0) == 0);
  CHECK(contains(*csv, ",step,dissect,"));
  CHECK(contains(*csv, ",metric,force_peak,all,"));

  // the bad session's report names the critical error
  req.session = c.sessions[3].id;
  req.format = ReportFormat::Text;
  CHECK(contains(make_report(*store, req).value(), "critical error: staple in the triangle of doom"));
  req.session = 999;
  CHECK_FALSE(make_report(*store, req).ok());
}

TEST_CASE("trainee report is a learning curve, cohort report puts trainees side by side", "[report]") {
  Cohort c;
  auto store = Store::open(c.db);
  REQUIRE(store.ok());
  ReportRequest req;
  req.trainee = "alice";
  req.format = ReportFormat::Json;
  auto m = json::parse(make_report(*store, req).value());
  REQUIRE(m.ok());
  CHECK((*m)["report"].as_string() == "trainee");
  REQUIRE((*m)["sessions"].items().size() == 3);
  const auto& curve = (*m)["learning_curves"].items().at(0);
  CHECK(curve["scenario"].as_string() == "tapp_inguinal");
  REQUIRE(curve["points"].items().size() == 3);
  // a cleaner run scores higher: the curve rises
  CHECK(curve["last_score"].as_number() > curve["first_score"].as_number());
  CHECK(curve["best_score"].as_number() == curve["last_score"].as_number());

  req.trainee.reset();
  auto cohort = json::parse(make_report(*store, req).value());
  REQUIRE(cohort.ok());
  CHECK((*cohort)["report"].as_string() == "cohort");
  const auto& rows = (*cohort)["scenarios"].items().at(0)["trainees"].items();
  REQUIRE(rows.size() == 2);
  CHECK(rows[0]["trainee"].as_string() == "alice");
  CHECK(rows[0]["sessions"].as_number() == 3);
  CHECK(rows[1]["trainee"].as_string() == "bob");
  CHECK(rows[1]["passed"].as_number() == 0);
  req.format = ReportFormat::Csv;
  auto csv = make_report(*store, req).value();
  CHECK(count(csv, "\n") == 3);
  req.format = ReportFormat::Text;
  CHECK(contains(make_report(*store, req).value(), "alice"));
  req.trainee = "nobody";
  CHECK_FALSE(make_report(*store, req).ok());
}

TEST_CASE("HTML reports render in headless Chromium with their SVG plots", "[report][html][browser]") {
  Cohort c;
  auto store = Store::open(c.db);
  REQUIRE(store.ok());
  ReportRequest req;
  req.format = ReportFormat::Html;
  req.session = c.sessions[0].id;
  const std::string session_html = make_report(*store, req).value();
  req.session.reset();
  req.trainee = "alice";
  const std::string trainee_html = make_report(*store, req).value();
  req.trainee.reset();
  const std::string cohort_html = make_report(*store, req).value();

  // self-contained: no scripts, no external resources
  for (const auto* page : {&session_html, &trainee_html, &cohort_html}) {
    CHECK_FALSE(contains(*page, "<script"));
    CHECK_FALSE(contains(*page, "http://www.w3.org/1999"));
    CHECK_FALSE(contains(*page, "src=\"http"));
  }
  CHECK(count(session_html, "<svg") == 5);  // paths from above, the front and the side, speed, force
  CHECK(contains(session_html, "class=\"threshold\""));
  CHECK(count(trainee_html, "<svg") == 5);  // total score and the four scored metrics

  if (std::system("command -v chromium > /dev/null 2>&1") != 0) {
    WARN("SKIP: chromium is not installed; the HTML report was not rendered in a browser");
    return;
  }
  struct Page {
    std::string name, html, title;
    std::size_t svgs;
    bool screenshot;
  };
  // each Chromium start costs several seconds on a loaded machine: the session page (the one with
  // the tool paths) is rendered to a PNG as well, the trainee page only to its DOM; the cohort page
  // uses the same renderer and is checked as text above
  CHECK(count(cohort_html, "<svg") == 2);  // scores per trainee, attempts to proficiency
  const std::vector<Page> pages = {{"session", session_html, "Trocar session", 5, true},
                                   {"trainee", trainee_html, "Trocar trainee alice", 5, false}};
  for (const auto& p : pages) {
    const std::string file = c.dir.file(p.name + ".html");
    std::ofstream(file) << p.html;
    const std::string profile = c.dir.file("profile-" + p.name);
    const std::string common =
        "chromium --headless --no-sandbox --disable-gpu --disable-background-networking --disable-component-update "
        "--disable-sync --no-first-run --user-data-dir=" + profile + " --window-size=1200,1600 ";
    std::string dom;
    const int rc = run(common + "--dump-dom file://" + file + " 2>" + c.dir.file(p.name + ".err"), dom);
    INFO(p.name << " page, chromium stderr: " << slurp(c.dir.file(p.name + ".err")));
    REQUIRE(rc == 0);
    // the rendered DOM has the title and every plot with its drawn series
    CHECK(contains(dom, "<title>" + p.title));
    CHECK(count(dom, "<svg") == p.svgs);
    CHECK(count(dom, "<polyline") >= p.svgs);
    CHECK_FALSE(contains(slurp(c.dir.file(p.name + ".err")), "Uncaught"));
    // every plot as the browser holds it: labelled axes, and each path view's line fills a sensible
    // part of its frame (the old views drew a 10 cm path as a sliver in a +-0.5 m box)
    CHECK(count(dom, "class=\"x-label\"") == p.svgs);
    CHECK(count(dom, "class=\"y-label\"") == p.svgs);
    for (const std::string& view : trocar::test::svg_elements(dom, "plot path")) {
      const auto frame = trocar::test::frame_box(view), line = trocar::test::series_box(view);
      REQUIRE_FALSE(line.empty());
      CHECK(line.x0 >= frame.x0 - 0.5);
      CHECK(line.x1 <= frame.x1 + 0.5);
      CHECK(line.y0 >= frame.y0 - 0.5);
      CHECK(line.y1 <= frame.y1 + 0.5);
      CHECK(std::max(line.width() / frame.width(), line.height() / frame.height()) > 0.6);
      CHECK(contains(view, "class=\"scale-bar\""));
    }
    if (p.name == "session") CHECK(trocar::test::svg_elements(dom, "plot path").size() == 3);
    if (p.name == "trainee") {
      CHECK(contains(dom, "Attempts to proficiency"));
      CHECK(count(dom, "class=\"band\"") == 0);  // the fixture's benchmarks are absolute: no expert band
      CHECK(contains(dom, "class=\"zscores\""));
    }
    if (!p.screenshot) continue;
    const std::string png = c.dir.file(p.name + ".png");
    std::string ignored;
    REQUIRE(run(common + "--screenshot=" + png + " file://" + file + " > /dev/null 2>&1", ignored) == 0);
    REQUIRE(std::filesystem::exists(png));
    // a blank page compresses to a few kB; one with tables and plots does not
    CHECK(std::filesystem::file_size(png) > 20000);
  }
}

TEST_CASE("trocar report on the command line", "[report][cli]") {
  const std::string trocar = std::string(TROCAR_BINARY_DIR) + "/apps/trocar";
  if (!std::filesystem::exists(trocar)) {
    WARN("SKIP: " << trocar << " is not built");
    return;
  }
  Cohort c;
  std::string out;
  CHECK(run(trocar + " report --db " + c.db + " --session " + std::to_string(c.sessions[1].id) + " --format json", out) == 0);
  auto m = json::parse(out);
  REQUIRE(m.ok());
  CHECK((*m)["session"]["id"].as_number() == c.sessions[1].id);
  const std::string html = c.dir.file("out.html");
  CHECK(run(trocar + " report --db " + c.db + " --trainee alice --format html --out " + html + " 2>/dev/null", out) == 0);
  CHECK(contains(slurp(html), "<svg"));
  CHECK(run(trocar + " report --db " + c.db + " --format xml 2>/dev/null", out) == 2);
  CHECK(run(trocar + " report --db " + c.db + " --bogus 2>/dev/null", out) == 2);
  CHECK(run(trocar + " report --db " + c.dir.file("missing.db") + " 2>/dev/null", out) == 1);
  CHECK_FALSE(std::filesystem::exists(c.dir.file("missing.db")));  // a report never creates a database

  // trocar replay: the stored samples reproduce the stored metrics
  CHECK(run(trocar + " replay " + std::to_string(c.sessions[2].id) + " --db " + c.db, out) == 0);
  INFO(out);
  CHECK(contains(out, " 0 mismatched"));
  CHECK(run(trocar + " replay 999 --db " + c.db + " 2>/dev/null", out) == 1);
  CHECK(run(trocar + " replay --db " + c.db + " 2>/dev/null", out) == 2);
}
