// Session messages carry their kind (SessionOptions::message): the same lines as the text printer,
// in the same order, each with the kind a host needs (banner, progress, step starts and results,
// hints, the procedure's end). The procedure's Lua time per step is in the result and stored as
// perf_counters next to the physics step times.
#include <cmath>
#include <string>
#include <utility>
#include <vector>

#include <catch2/catch.hpp>

#include "drill_test_util.h"
#include "trocar/session/session.h"

using namespace trocar;
using session::MessageKind;

namespace {

bool starts(const std::string& s, const char* p) { return s.rfind(p, 0) == 0; }
bool has(const std::string& s, const char* p) { return s.find(p) != std::string::npos; }

}  // namespace

TEST_CASE("session messages: each line has its kind, and the text is what print gets", "[session][messages]") {
  std::vector<std::pair<MessageKind, std::string>> with_kind;
  std::vector<std::string> printed;
  drill_test::TempDb db("messages");
  session::SessionResult res;
  for (int pass = 0; pass < 2; ++pass) {  // once through `message`, once through `print`
    lua::LoadResult r = drill_test::load_drill();
    session::SessionOptions o;
    o.device = "scripted:novice";
    o.db_path = pass == 0 ? db.path : "none";
    o.progress_interval = 2.0;
    if (pass == 0)
      o.message = [&](MessageKind k, const std::string& t) { with_kind.emplace_back(k, t); };
    else
      o.print = [&](const std::string& t) { printed.push_back(t); };
    auto s = run_session(*r.scenario, o);
    REQUIRE(s.ok());
    if (pass == 0) res = s.value();
  }
  REQUIRE(with_kind.size() == printed.size());
  for (std::size_t i = 0; i < printed.size(); ++i) {
    const auto& [kind, text] = with_kind[i];
    INFO(i << ": [" << session::message_kind_name(kind) << "] " << text);
    if (i == 0) CHECK(kind == MessageKind::kBanner);
    if (!has(text, "  ... t = ")) CHECK(text == printed[i]);  // progress lines carry wall-time rates
    switch (kind) {
      case MessageKind::kBanner: CHECK(starts(text, "scenario 'flap_retraction'")); break;
      case MessageKind::kProgress: CHECK(starts(text, "  ... t = ")); break;
      case MessageKind::kStepStarted: CHECK(has(text, "' started: ")); break;
      case MessageKind::kStepFinished: CHECK(has(text, "' completed in ")); break;
      case MessageKind::kStepFailed: CHECK(has(text, "FAILED (critical): the peritoneum tore")); break;
      case MessageKind::kHint: CHECK(has(text, "  hint: ")); break;
      case MessageKind::kProcedureEnded: CHECK(has(text, "procedure ended: stopped after a critical error")); break;
      default: FAIL("unexpected kind " << session::message_kind_name(kind) << ": " << text);
    }
  }
  auto count = [&](MessageKind k) {
    int n = 0;
    for (const auto& m : with_kind) n += m.first == k ? 1 : 0;
    return n;
  };
  CHECK(count(MessageKind::kStepStarted) == 4);
  CHECK(count(MessageKind::kStepFinished) == 3);
  CHECK(count(MessageKind::kStepFailed) == 1);
  CHECK(count(MessageKind::kHint) == 1);
  CHECK(count(MessageKind::kProgress) == 3);
  CHECK(count(MessageKind::kProcedureEnded) == 1);

  // the Lua time per step: measured, in the result and stored as perf_counters
  CHECK(res.lua_time_median >= 0.0);
  CHECK(res.lua_time_p99 >= res.lua_time_median);
  CHECK(res.lua_time_p99 > 0.0);
  REQUIRE(res.session_id > 0);
  CHECK(drill_test::counter(db.path, res.session_id, "lua_step_median_s") == Approx(res.lua_time_median));
  CHECK(drill_test::counter(db.path, res.session_id, "lua_step_p99_s") == Approx(res.lua_time_p99));
}
