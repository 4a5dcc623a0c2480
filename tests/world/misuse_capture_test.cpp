// The assert and log hooks (trocar/diagnostics.h): a host handler receives the engine's misuse
// reports and log lines. Also home of the listener that records reports for every test_world case
// (misuse_capture.h).
#define CATCH_CONFIG_EXTERNAL_INTERFACES  // TestEventListenerBase, for the listener below
#include <catch2/catch.hpp>

#include <limits>
#include <mutex>
#include <string>
#include <vector>

#include "misuse_capture.h"
#include "trocar/diagnostics.h"
#include "world_fixtures.h"

namespace trocar::test {
namespace {
std::mutex g_mutex;
std::vector<MisuseReport> g_reports;
}  // namespace

void record_misuse(const char* expr, const char* file, int line, const char* message) {
  const std::lock_guard<std::mutex> lock(g_mutex);
  g_reports.push_back({expr, file, line, message});
}
const std::vector<MisuseReport>& misuse_reports() { return g_reports; }
std::size_t misuse_count() {
  const std::lock_guard<std::mutex> lock(g_mutex);
  return g_reports.size();
}
void clear_misuse() {
  const std::lock_guard<std::mutex> lock(g_mutex);
  g_reports.clear();
}

namespace {
struct MisuseListener : Catch::TestEventListenerBase {
  using TestEventListenerBase::TestEventListenerBase;
  void testCaseStarting(const Catch::TestCaseInfo& info) override {
    TestEventListenerBase::testCaseStarting(info);
    clear_misuse();
    set_assert_handler(&record_misuse);
    set_log_handler(nullptr);
  }
};
}  // namespace
}  // namespace trocar::test

using TrocarMisuseListener = trocar::test::MisuseListener;
CATCH_REGISTER_LISTENER(TrocarMisuseListener)

using namespace trocar;

namespace {

struct HostReport {
  int calls = 0;
  std::string expr, file, message;
  int line = 0;
};
HostReport g_host;

void host_assert(const char* expr, const char* file, int line, const char* message) {
  ++g_host.calls;
  g_host.expr = expr;
  g_host.file = file;
  g_host.line = line;
  g_host.message = message;
}

struct HostLog {
  std::vector<std::pair<LogLevel, std::string>> lines;
};
HostLog g_log;
void host_log(LogLevel level, const char* message) { g_log.lines.emplace_back(level, message); }

}  // namespace

TEST_CASE("diagnostics: a host assert handler receives the misuse report and the call continues") {
  WorldDef def;
  def.tissues.push_back(test::tissue_def("sheet", test::pinned_sheet(5, 0.005, 0.001), 2));
  World world = test::make_world(std::move(def));
  const TissueId sheet = world.find_tissue("sheet");

  g_host = HostReport{};
  set_assert_handler(&host_assert);
  REQUIRE(assert_handler() == &host_assert);
  const TissueState& s = world.tissue_state(TissueId{});
  set_assert_handler(&test::record_misuse);

  CHECK(s.pos.empty());  // the harmless result
  REQUIRE(g_host.calls == 1);
  CHECK(g_host.message.find("World::tissue_state") != std::string::npos);
  CHECK(g_host.message.find("null id") != std::string::npos);
  CHECK(g_host.file.find("world.cpp") != std::string::npos);
  CHECK(g_host.line > 0);
  CHECK(g_host.expr == "is_valid(id)");
  CHECK(test::misuse_count() == 0);  // only the host's handler saw it
  CHECK(world.warnings().invalid_id == 1);

  // a node index out of range names the call, the node and the tissue
  g_host = HostReport{};
  set_assert_handler(&host_assert);
  world.set_external_force(sheet, 25, Vec3{1.0, 0.0, 0.0});  // 25 nodes: 0..24
  set_assert_handler(&test::record_misuse);
  REQUIRE(g_host.calls == 1);
  CHECK(g_host.message.find("World::set_external_force: node 25 out of range for tissue 'sheet' (25 nodes)") !=
        std::string::npos);
  CHECK(world.warnings().node_out_of_range == 1);

  // nullptr restores the default handler
  set_assert_handler(nullptr);
  CHECK(assert_handler() == nullptr);
  set_assert_handler(&test::record_misuse);
}

TEST_CASE("diagnostics: the log handler receives warnings, the first non-finite input is logged once") {
  WorldDef def;
  def.tissues.push_back(test::tissue_def("sheet", test::pinned_sheet(5, 0.005, 0.001), 2));
  def.instruments.push_back(test::vertical_grasper(Vec3{0.0, 0.0, 0.03}));
  World world = test::make_world(std::move(def));
  const InstrumentId tool = world.find_instrument("grasper");
  const TissueId sheet = world.find_tissue("sheet");
  g_log = HostLog{};
  set_log_handler(&host_log);
  REQUIRE(log_handler() == &host_log);
  InstrumentInput bad = world.instrument_input(tool);
  bad.handle_offset.x = std::numeric_limits<double>::quiet_NaN();
  world.set_instrument_input(tool, bad);
  world.set_external_force(sheet, 12, Vec3{0.0, 0.0, std::numeric_limits<double>::infinity()});
  log_message(LogLevel::kInfo, "host line");
  set_log_handler(nullptr);
  REQUIRE(g_log.lines.size() == 2);
  CHECK(g_log.lines[0].first == LogLevel::kWarning);
  CHECK(g_log.lines[0].second.find("World::set_instrument_input: non-finite input ignored") != std::string::npos);
  CHECK(g_log.lines[1].first == LogLevel::kInfo);
  CHECK(g_log.lines[1].second == "host line");
  CHECK(world.warnings().non_finite_input == 2);
  CHECK(world.external_force(sheet, 12) == Vec3{});
  CHECK(is_finite(world.instrument_input(tool).handle_offset));
  CHECK(test::misuse_count() == 0);  // data glitches are warnings, not programmer errors
  CHECK(std::string(log_level_name(LogLevel::kError)) == "error");
}
