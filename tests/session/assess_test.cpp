// Issue [assess]: every hole an educator found in the flap drill's scoring, each with its trajectory,
// run through the real session (physics, procedure, recorder, scoring) and checked in the stored
// record; the scripted populations; the validity report on a small cohort.
#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>
#include <string>

#include <catch2/catch.hpp>

#include "drill_test_util.h"
#include "trocar/metrics/store.h"
#include "trocar/session/cohort.h"
#include "trocar/session/population.h"
#include "trocar/session/session.h"

using namespace trocar;
using drill_test::TempDb;

namespace {

struct Key {
  double t, x, y, z;
  int close;
};

// writes a keyframe CSV for a `scripted:FILE.csv` device
std::string write_csv(const std::string& name, const std::vector<Key>& keys) {
  const std::string path = std::string(TROCAR_BINARY_DIR) + "/assess_" + name + ".csv";
  std::ofstream f(path);
  f << "t,x,y,z,jaw,jaw_close\n";  // jaw angle 0 would read as closed: open jaws are 30 degrees
  for (const Key& k : keys)
    f << k.t << "," << k.x << "," << k.y << "," << k.z << "," << (k.close ? 0.0 : 0.5236) << "," << k.close << "\n";
  return path;
}

struct Run {
  session::SessionResult result;
  std::map<std::string, double> metrics;  // "name" or "name@instrument"
  metrics::StoredScore score;
  std::string outcome;
};

Run run(const std::string& device, const std::string& dbname, double end_after = -1.0, std::int64_t seed = -1,
        int attempt = 0) {
  auto loaded = drill_test::load_drill();
  TempDb db(dbname);
  session::SessionOptions so;
  so.device = device;
  so.db_path = db.path;
  so.progress_interval = 0;
  so.print = [](const std::string&) {};
  so.end_after = end_after;
  so.seed = seed;
  so.attempt = attempt;
  auto r = session::run_session(*loaded.scenario, so);
  REQUIRE(r.ok());
  Run out;
  out.result = *r;
  auto st = metrics::Store::open(db.path);
  REQUIRE(st.ok());
  auto mv = st->metrics(r->session_id);
  REQUIRE(mv.ok());
  for (const auto& m : *mv) out.metrics[m.instrument < 0 ? m.name : m.name + "@grasper"] = m.value;
  auto sc = st->score(r->session_id);
  REQUIRE(sc.ok());
  REQUIRE(sc->has_value());
  out.score = **sc;
  auto info = st->session(r->session_id);
  REQUIRE(info.ok());
  out.outcome = info->outcome;
  return out;
}

// The flap's free edge is at y = +0.02 m, 0.5 mm above the wall (z = 0); the instrument starts at
// (0, 0.05, 0.03). Wall nodes lie on a 1 cm grid, e.g. (0, 0.03, 0) just beyond the flap's edge.
constexpr double kStartY = 0.05, kStartZ = 0.03;

}  // namespace

TEST_CASE("assess: the shipped expert passes with the view, orientation and both forces recorded", "[assess][holes]") {
  const Run e = run("scripted:expert", "assess_expert");
  CHECK(e.outcome == "completed");
  CHECK(e.score.passed);
  // the 30 degree scope looks down at the flap: the expert's tip never leaves the view
  // (the scope's axis alone read 4.3 s out of view)
  CHECK(e.metrics.at("time_out_of_view@grasper") == Approx(0.0).margin(1e-9));
  // orientation is recorded: the shaft swings about the port, so the angular path is not 0
  CHECK(e.metrics.at("angular_path@grasper") > 0.2);
  CHECK(e.metrics.at("angular_path@grasper") < 2.0);
  // the tissue force and the force sent to the device are both stored: the device gets the handle
  // force (the fulcrum's lever scales the tip force), so they differ. Since contact became a
  // pressure over the real surface ([scale]), the expert no longer presses the wall: it folds the
  // weightless flap over its hinge (flexion and hinge springs: about 8 mN), far below the 0.55 N
  // the padded contact spheres gave. The bounds say "recorded, and only the fold", not "zero".
  CHECK(e.metrics.at("force_peak@grasper") > 0.002);
  CHECK(e.metrics.at("force_peak@grasper") < 0.2);
  CHECK(e.metrics.at("device_force_peak@grasper") > 0.002);
  CHECK(e.metrics.at("device_force_peak@grasper") != Approx(e.metrics.at("force_peak@grasper")).epsilon(1e-3));
  // safety per tissue: well below the tear limit, the wall only touched
  CHECK(e.metrics.at("tissue_strain_peak.peritoneum") < 0.5);
  CHECK(e.metrics.at("tissue_strain_peak.wall") < 0.5);
  CHECK(e.metrics.at("grasps.wall") == 0);
  CHECK(e.metrics.at("grasps.peritoneum") == 1);
  CHECK(e.metrics.at("penetration_max.wall") < 0.006);
  // LDLJ over the task phase is a plausible whole-task value, never positive
  CHECK(e.metrics.at("smoothness_ldlj@grasper") < -5.0);
}

TEST_CASE("assess: a session that does nothing is stored as not passed", "[assess][holes]") {
  const std::string csv = write_csv("nothing", {{0, 0, kStartY, kStartZ, 0}, {8, 0, kStartY, kStartZ, 0}});
  const Run r = run("scripted:" + csv, "assess_nothing");
  CHECK(r.outcome != "completed");
  CHECK_FALSE(r.score.passed);
  CHECK_FALSE(r.result.passed);
  // no credit for the time of a session that did not finish (it scored 87.5 before)
  CHECK(r.score.score < 70.0);
}

TEST_CASE("assess: a reach through empty air does not pass and does not beat the expert", "[assess][holes]") {
  const std::string csv = write_csv("air", {{0, 0, kStartY, kStartZ, 0}, {1.5, 0, 0.024, 0.008, 0},
                                            {2.2, 0, 0.021, 0.0035, 0}, {6, 0, 0.021, 0.0035, 0}});
  const Run r = run("scripted:" + csv, "assess_air");
  const Run e = run("scripted:expert", "assess_air_expert");
  CHECK(r.outcome != "completed");
  CHECK_FALSE(r.score.passed);
  CHECK(r.score.score < e.score.score);
}

TEST_CASE("assess: grasp then let go does not pass", "[assess][holes]") {
  const std::string csv = write_csv("letgo", {{0, 0, kStartY, kStartZ, 0}, {1.5, 0, 0.024, 0.008, 0},
                                              {2.2, 0, 0.021, 0.0035, 0}, {2.6, 0, 0.021, 0.0035, 1},
                                              {3.4, 0, 0.021, 0.0035, 0}, {7, 0, 0.021, 0.0035, 0}});
  const Run r = run("scripted:" + csv, "assess_letgo");
  CHECK(r.outcome != "completed");
  CHECK_FALSE(r.score.passed);
  CHECK(r.metrics.at("grasps.peritoneum") >= 1);
}

TEST_CASE("assess: quitting early earns no time credit", "[assess][holes]") {
  const Run r = run("scripted:expert", "assess_quit", 6.0);  // the expert's trajectory stopped at 6 s
  CHECK(r.outcome != "completed");
  CHECK_FALSE(r.score.passed);
  // the stored per-rule detail: total_time scores 0 and is flagged
  CHECK(r.score.details_json.find("\"no_time_credit\":true") != std::string::npos);
  const Run e = run("scripted:expert", "assess_quit_expert");
  CHECK(r.score.score < e.score.score);
}

TEST_CASE("assess: stabbing 13 mm into the wall fails as a safety violation", "[assess][holes]") {
  const std::string csv = write_csv("stab", {{0, 0, kStartY, kStartZ, 0}, {1.5, 0, 0.035, 0.01, 0},
                                             {2.5, 0, 0.035, -0.013, 0}, {3.5, 0, 0.035, -0.013, 0},
                                             {4.5, 0, 0.035, 0.02, 0}, {6, 0, 0.035, 0.02, 0}});
  const Run r = run("scripted:" + csv, "assess_stab");
  CHECK_FALSE(r.score.passed);
  CHECK(r.score.critical_failure);
  CHECK(r.metrics.at("penetration_max.wall") > 0.009);
  CHECK(r.metrics.at("tissue_strain_peak.wall") > 0.8);
}

TEST_CASE("assess: grasping the wall and yanking it fails (wrong tissue)", "[assess][holes]") {
  const std::string csv = write_csv("yank", {{0, 0, kStartY, kStartZ, 0}, {1.5, 0, 0.03, 0.008, 0},
                                             {2.2, 0, 0.03, 0.0, 0}, {2.6, 0, 0.03, 0.0, 1},
                                             {3.6, 0, 0.04, 0.04, 1}, {5, 0, 0.04, 0.04, 1},
                                             {5.3, 0, 0.04, 0.04, 0}, {6, 0, 0.04, 0.04, 0}});
  const Run r = run("scripted:" + csv, "assess_yank");
  CHECK_FALSE(r.score.passed);
  CHECK(r.score.critical_failure);
  CHECK(r.metrics.at("grasps.wall") >= 1);
}

TEST_CASE("assess: an over-retraction tears the flap and the strain metric shows it", "[assess][holes]") {
  const std::string csv = write_csv("over", {{0, 0, kStartY, kStartZ, 0}, {1.5, 0, 0.024, 0.008, 0},
                                             {2.2, 0, 0.021, 0.0035, 0}, {2.6, 0, 0.021, 0.0035, 1},
                                             {4.0, 0, -0.01, 0.045, 1}, {5.5, 0, -0.11, 0.004, 1},
                                             {9.0, 0, -0.11, 0.004, 1}, {9.3, 0, -0.11, 0.004, 0},
                                             {10, 0, -0.05, 0.05, 0}});
  const Run r = run("scripted:" + csv, "assess_over");
  CHECK_FALSE(r.score.passed);
  CHECK(r.score.critical_failure);
  // the peak force alone does not tell (the issue: torn at the expert's peak force); the strain does
  CHECK(r.metrics.at("tissue_strain_peak.peritoneum") >= 1.0);
}

TEST_CASE("assess: scripted populations are reproducible and differ by seed and attempt", "[assess][population]") {
  auto loaded = drill_test::load_drill();
  const lua::TrajectoryDef* tmpl = session::population_template(*loaded.scenario);
  REQUIRE(tmpl);
  auto keys = [&](session::Skill s, std::uint64_t seed, int attempt) {
    auto k = session::synthesize_attempt(session::draw_trainee(s, seed), *tmpl, attempt);
    REQUIRE(k.ok());
    return *k;
  };
  const auto a = keys(session::Skill::Novice, 3, 0), b = keys(session::Skill::Novice, 3, 0);
  REQUIRE(a.size() == b.size());
  for (std::size_t i = 0; i < a.size(); ++i) CHECK(a[i].position.x == b[i].position.x);
  CHECK(keys(session::Skill::Novice, 3, 1).back().t != a.back().t);
  CHECK(keys(session::Skill::Novice, 4, 0).back().t != a.back().t);
  // skill-dependent timing: the mean duration grows expert < intermediate < novice
  double d[3] = {0, 0, 0};
  const session::Skill skills[3] = {session::Skill::Expert, session::Skill::Intermediate, session::Skill::Novice};
  for (int g = 0; g < 3; ++g)
    for (std::uint64_t s = 1; s <= 20; ++s) d[g] += keys(skills[g], s, 0).back().t / 20.0;
  CHECK(d[0] < d[1]);
  CHECK(d[1] < d[2]);
  // an expert of the population completes and passes the drill
  const Run e = run("scripted:expert", "assess_pop_expert", -1.0, 7, 0);
  CHECK(e.outcome == "completed");
  CHECK(e.score.passed);
}

TEST_CASE("assess: statistics have their known answers", "[assess][stats]") {
  using namespace trocar::session;
  CHECK(median({3, 1, 2}) == 2);
  CHECK(median({4, 1, 2, 3}) == 2.5);
  CHECK(robust_spread({1, 2, 3, 4, 5}) == Approx(1.4826));
  CHECK(auc({3, 4, 5}, {0, 1, 2}) == 1.0);
  CHECK(auc({1, 2}, {1, 2}) == 0.5);
  CHECK(overlapping_pairs({3, 4, 5}, {0, 1, 3}) == 1);
  CHECK(cohens_d({1, 2, 3}, {4, 5, 6}) == Approx(-3.0));
  // perfect agreement -> 1; a constant offset between attempts lowers absolute agreement
  CHECK(icc_2_1({{1, 1}, {2, 2}, {3, 3}}) == Approx(1.0));
  // Shrout & Fleiss (1979) Table 2 data (6 targets, 4 judges): ICC(2,1) = 0.29
  CHECK(icc_2_1({{9, 2, 5, 8}, {6, 1, 3, 2}, {8, 4, 6, 8}, {7, 1, 2, 6}, {10, 5, 6, 9}, {6, 2, 4, 7}}) ==
        Approx(0.29).margin(0.005));
}

TEST_CASE("assess: validity on a small cohort: expert and novice totals do not overlap", "[assess][validity]") {
  session::CohortOptions co;
  co.scenario_path = drill_test::kDrill;
  co.data_root = TROCAR_SOURCE_DIR;
  co.threads = 4;
  std::vector<session::CohortSession> groups[3];
  const session::Skill skills[3] = {session::Skill::Expert, session::Skill::Intermediate, session::Skill::Novice};
  for (int g = 0; g < 3; ++g) {
    auto c = session::run_cohort(co, skills[g], 5, 1, 1);
    REQUIRE(c.ok());
    groups[g] = *c;
  }
  const session::ValidityReport r = session::validity_from_cohorts(groups, {}, 1);
  INFO(session::validity_text(r));
  CHECK(r.no_overlap);
  CHECK(r.intermediates_between);
  CHECK(r.total.auc_expert_novice == 1.0);
  CHECK(r.total.group[0].passed == 5);
  CHECK(r.total.group[2].passed == 0);
}
