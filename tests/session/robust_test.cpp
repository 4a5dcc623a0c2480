// Issue 14 at the session layer: a broken scene is a simulation fault (aborted, never scored),
// SIGINT/SIGTERM end a session cleanly, a device that sends inf is named as such, documented
// device input works, `--device ""` is refused (docs/security.md).
#include <catch2/catch.hpp>

#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <limits>
#include <memory>
#include <string>

#include "scenario_test_util.h"
#include "trocar/haptics/device.h"
#include "trocar/metrics/store.h"
#include "trocar/session/session.h"
#include "trocar/session/stop.h"

using namespace trocar;
using namespace trocar::lua;
using namespace trocar::session;
using test::contains;

namespace {

namespace fs = std::filesystem;

struct TempDb {
  std::string path;
  TempDb() {
    std::string tmpl = (fs::temp_directory_path() / "trocar-robust-XXXXXX").string();
    if (char* p = ::mkdtemp(tmpl.data())) path = std::string(p) + "/s.db";
  }
  ~TempDb() {
    std::error_code ec;
    fs::remove_all(fs::path(path).parent_path(), ec);
  }
};

std::unique_ptr<Scenario> tutorial() {
  LoadResult r = load_scenario(TROCAR_SOURCE_DIR "/scenarios/tutorial/lift_sheet.lua", test::options());
  INFO(test::all_problems(r));
  REQUIRE(r.ok());
  return std::move(r.scenario);
}

SessionOptions quiet(const std::string& db) {
  SessionOptions o;
  o.db_path = db;
  o.progress_interval = 0;
  o.print = [](const std::string&) {};
  return o;
}

// sends a finite pose for a while, then inf
class InfDevice final : public haptics::Device {
 public:
  const char* name() const override { return "inf-device"; }
  haptics::DeviceLimits limits() const override {
    haptics::DeviceLimits l;
    l.max_force = 100;
    l.max_force_rate = 1e6;
    return l;
  }
  haptics::DeviceStatus read(double now, haptics::DeviceInput* out) override {
    out->time = now;
    out->position = Vec3{0, 0, 0.05};
    if (now > 0.2) out->position.x = std::numeric_limits<double>::infinity();
    out->jaw_angle = 0.5;
    return haptics::DeviceStatus::kOk;
  }
  haptics::DeviceStatus write(const haptics::DeviceOutput&) override { return haptics::DeviceStatus::kOk; }
};

}  // namespace

TEST_CASE("robust 6: a persistently firing step guard aborts the session as a simulation fault, "
          "never scored", "[robust][session]") {
  auto s = tutorial();
  // a guard that fires on every step (as with gravity 1e308): node speeds over 1 nm/s are "unstable"
  for (auto& t : s->world.tissues) t.guard_settings.max_speed = 1e-9;
  TempDb db;
  auto r = run_session(*s, quiet(db.path));
  REQUIRE(r.ok());
  CHECK(r->outcome == "aborted");
  CHECK_FALSE(r->scored);
  CHECK_FALSE(r->passed);
  bool named = false;
  for (const auto& why : r->reasons) named = named || contains(why, "simulation fault");
  CHECK(named);
  auto store = metrics::Store::open(db.path);
  REQUIRE(store.ok());
  auto info = store->session(r->session_id);
  REQUIRE(info.ok());
  CHECK(info->outcome == "aborted");
  CHECK(contains(info->abort_reason, "simulation fault"));
  CHECK_FALSE(info->score.has_value());
}

TEST_CASE("robust 8: a stop request (SIGINT) ends the session cleanly, stored as aborted",
          "[robust][session]") {
  auto s = tutorial();
  TempDb db;
  SessionOptions o = quiet(db.path);
  int steps = 0;
  o.on_step = [&](const World&, const ProcedureRunner&) {
    if (++steps == 200) std::raise(SIGINT);  // the handler below turns it into a stop request
    return true;
  };
  install_stop_signals();
  clear_stop();
  auto r = run_session(*s, o);
  clear_stop();
  std::signal(SIGINT, SIG_DFL);
  std::signal(SIGTERM, SIG_DFL);
  REQUIRE(r.ok());
  CHECK(r->outcome == "aborted");
  CHECK_FALSE(r->scored);
  CHECK(steps < 400);
  auto store = metrics::Store::open(db.path);
  REQUIRE(store.ok());
  auto info = store->session(r->session_id);
  REQUIRE(info.ok());
  CHECK(info->outcome == "aborted");
  CHECK(info->abort_reason == "interrupted by SIGINT");
  CHECK(info->end_unix.has_value());
}

TEST_CASE("robust 9: a device that sends inf is named as such, and inf never reaches the world",
          "[robust][session]") {
  auto s = tutorial();
  SessionOptions o = quiet("none");
  o.make_device = [] { return std::make_unique<InfDevice>(); };
  bool finite = true;
  o.on_step = [&](const World& w, const ProcedureRunner&) {
    finite = finite && is_finite(w.instrument_tip(w.instrument_at(0)));
    return true;
  };
  auto r = run_session(*s, o);
  REQUIRE(r.ok());
  CHECK(finite);
  CHECK(r->outcome == "aborted");
  std::string all;
  for (const auto& why : r->reasons) all += why + "\n";
  INFO(all);
  CHECK(contains(all, "non-finite"));
  CHECK_FALSE(contains(all, "stopped answering"));
}

TEST_CASE("robust 9: in realtime mode (haptic thread) a device that sends inf is named as such too",
          "[robust][session]") {
  auto s = tutorial();
  SessionOptions o = quiet("none");
  o.realtime = true;  // the haptic thread reads the device; the session ends about 0.3 s in
  o.make_device = [] { return std::make_unique<InfDevice>(); };
  auto r = run_session(*s, o);
  REQUIRE(r.ok());
  CHECK(r->outcome == "aborted");
  std::string all;
  for (const auto& why : r->reasons) all += why + "\n";
  INFO(all);
  CHECK(contains(all, "non-finite"));
  CHECK_FALSE(contains(all, "stopped answering"));
}

TEST_CASE("robust 7: --device \"\" is refused, not taken as no device", "[robust][session]") {
  const std::string exe = std::string(TROCAR_BINARY_DIR) + "/apps/trocar";
  if (!std::ifstream(exe)) {
    WARN("trocar executable not built; skipping");
    return;
  }
  const std::string cmd = exe + " run " TROCAR_SOURCE_DIR "/scenarios/tutorial/lift_sheet.lua --db none --device '' > /dev/null 2>&1";
  const int rc = std::system(cmd.c_str());
  CHECK(WIFEXITED(rc));
  CHECK(WEXITSTATUS(rc) == 2);
}

TEST_CASE("robust 2: sim.emit sizes are bounded and charged at run time", "[robust][session]") {
  std::ifstream in(TROCAR_SOURCE_DIR "/scenarios/tutorial/lift_sheet.lua");
  const std::string text((std::istreambuf_iterator<char>(in)), {});
  auto run_with = [&](const std::string& on_start) {
    std::string code = text;
    const auto at = code.find("step \"reach\" {");
    REQUIRE(at != std::string::npos);
    code.insert(at + 14, "\n  on_start = function() " + on_start + " end,");
    LoadResult r = load_scenario_string(code, "emit.lua", test::options());
    INFO(test::all_problems(r));
    REQUIRE(r.ok());
    auto res = run_session(*r.scenario, quiet("none"));
    REQUIRE(res.ok());
    std::string all = res->outcome + "\n";
    for (const auto& why : res->reasons) all += why + "\n";
    for (const auto& st : res->steps) all += st.failure + "\n";
    return all;
  };
  const std::string keys = run_with("local t = {} for i = 1, 100 do t['k' .. i] = i end sim.emit('big', t)");
  INFO(keys);
  CHECK(contains(keys, "at most 64 keys"));
  const std::string bytes = run_with("sim.emit('big', { text = string.rep('x', 100000) })");
  CHECK(contains(bytes, "larger than the limit"));
  const std::string flood = run_with("for i = 1, 200000 do sim.emit('x') end");
  CHECK((contains(flood, "more than 100000 events") || contains(flood, "instruction budget")));
}

TEST_CASE("institution: a station that cannot reach its server records locally and says so", "[session][store]") {
  TempDb local;  // the station's local file
  const std::string sockets = std::filesystem::path(local.path).parent_path().string();  // no server here
  ::setenv("TROCAR_LOCAL_DB", local.path.c_str(), 1);
  auto s = tutorial();
  SessionOptions o = quiet("host=" + sockets + " dbname=trocar user=alice password=s3cr3t connect_timeout=2");
  std::string said;
  o.print = [&](const std::string& line) { said += line + "\n"; };
  auto r = run_session(*s, o);
  REQUIRE(r.ok());
  INFO(said);
  CHECK(r->db_path == local.path);
  CHECK(contains(said, "recording to the local file " + local.path));
  CHECK(contains(said, "trocar sync --from"));
  CHECK_FALSE(contains(said, "s3cr3t"));
  auto store = metrics::Store::open(local.path);
  REQUIRE(store.ok());
  auto info = store->session(r->session_id);
  REQUIRE(info.ok());
  CHECK(info->outcome == r->outcome);
  // a host that wants the server or nothing
  o.offline_fallback = false;
  auto refused = run_session(*s, o);
  CHECK_FALSE(refused.ok());
  ::unsetenv("TROCAR_LOCAL_DB");
}
