// The landmark drill on the inguinal anatomy (scenarios/drills/landmarks.lua, the assets of
// docs/anatomy.md) end to end: the scripted expert touches every target landmark and passes on
// either side and with any defect; the scripted novice presses over the triangle of doom, which
// ends the session with a critical error; the scene carries the regions with their kinds.
#include <catch2/catch.hpp>

#include <cstdio>
#include <map>
#include <string>

#include "scenario_test_util.h"
#include "trocar/session/session.h"

using namespace trocar;
using namespace trocar::lua;
using namespace trocar::session;
using test::contains;

namespace {

LoadResult load_landmarks(std::map<std::string, std::string> params) {
  LoadOptions o = test::options();
  o.params = std::move(params);
  LoadResult r = load_scenario(TROCAR_SOURCE_DIR "/scenarios/drills/landmarks.lua", o);
  INFO(test::all_problems(r));
  REQUIRE(r.ok());
  return r;
}

SessionResult run(Scenario& s, const std::string& who) {
  SessionOptions o;
  o.device = "scripted:" + who;
  o.db_path = std::string(TROCAR_BINARY_DIR) + "/landmarks_" + who + ".db";
  for (const char* x : {"", "-wal", "-shm"}) std::remove((o.db_path + x).c_str());
  o.progress_interval = 0;
  o.print = [](const std::string&) {};
  auto r = run_session(s, o);
  for (const char* x : {"", "-wal", "-shm"}) std::remove((o.db_path + x).c_str());
  if (!r.ok()) FAIL(r.error().message());
  return r.value();
}

std::string joined(const std::vector<std::string>& v) {
  std::string s;
  for (const auto& x : v) s += x + "\n";
  return s;
}

}  // namespace

TEST_CASE("landmarks: the scene has every landmark and danger zone with its kind, the chosen defect only",
          "[session][anatomy]") {
  LoadResult r = load_landmarks({{"defect", "direct"}});
  const Scenario& s = *r.scenario;
  std::map<std::string, RegionKind> kinds;
  for (const RegionDef& g : s.world.regions) kinds[g.name] = g.kind;
  for (const char* l : {"coopers_ligament", "inferior_epigastric_vessels", "vas_deferens", "spermatic_vessels",
                        "external_iliac_artery", "external_iliac_vein", "iliopubic_tract", "femoral_canal",
                        "pubic_tubercle", "internal_ring"}) {
    INFO(l);
    REQUIRE(kinds.count(l) == 1);
    CHECK(kinds.at(l) == RegionKind::kLandmark);
  }
  CHECK(kinds.at("triangle_of_doom") == RegionKind::kDanger);
  CHECK(kinds.at("triangle_of_pain") == RegionKind::kDanger);
  CHECK(kinds.at("myopectineal_orifice") == RegionKind::kMpo);
  CHECK(kinds.at("defect_direct") == RegionKind::kDefect);
  CHECK(kinds.count("defect_indirect") == 0);
  // the direct sac is in the scene, the other two are not; the peritoneum is the one deformable tissue
  int deformable = 0;
  bool direct_sac = false, indirect_sac = false;
  for (const TissueDef& t : s.world.tissues) {
    std::size_t fixed = 0;
    for (NodeKind k : t.model.node_kind) fixed += k != NodeKind::kFree;
    if (fixed < t.model.node_kind.size()) ++deformable;
    direct_sac = direct_sac || t.name == "sac_direct";
    indirect_sac = indirect_sac || t.name == "sac_indirect";
  }
  CHECK(deformable == 1);
  CHECK(direct_sac);
  CHECK_FALSE(indirect_sac);
  // the left side is the right one mirrored: every region centre at -x
  LoadResult left = load_landmarks({{"side", "left"}});
  for (const RegionDef& g : left.scenario->world.regions)
    if (g.shape == RegionShape::kSphere) CHECK(g.center.x < 0.0);
}

TEST_CASE("landmarks: the scripted expert touches every target and passes, right and left", "[session][anatomy]") {
  for (const auto& params : {std::map<std::string, std::string>{},
                             std::map<std::string, std::string>{{"side", "left"}, {"defect", "femoral"}}}) {
    LoadResult r = load_landmarks(params);
    const SessionResult e = run(*r.scenario, "expert");
    INFO(joined(e.reasons));
    CHECK(e.outcome == "completed");
    CHECK(e.passed);
    CHECK(e.steps.size() >= 5);
    for (const auto& st : e.steps) CHECK(st.completed);
  }
}

TEST_CASE("landmarks: the scripted novice presses over the triangle of doom: a critical error, not passed",
          "[session][anatomy]") {
  LoadResult r = load_landmarks({});
  const SessionResult n = run(*r.scenario, "novice");
  const std::string why = joined(n.reasons);
  INFO(why);
  CHECK_FALSE(n.passed);
  CHECK(n.outcome != "completed");
  CHECK(contains(why, "danger zone"));
}
