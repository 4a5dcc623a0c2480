// Issue 14 at the metrics layer: damaged or altered database rows and hostile JSON are refused with
// a clear error, never read past a buffer; `report` refuses to overwrite the database and escapes
// control characters (docs/security.md).
#include <catch2/catch.hpp>

#include <sqlite3.h>
#include <sys/wait.h>

#include <cstdint>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <string>
#include <vector>

#include "../../metrics/src/sample_codec.h"
#include "session_fixture.h"
#include "temp_dir.h"
#include "trocar/metrics/json.h"
#include "trocar/metrics/report.h"
#include "trocar/metrics/scoring.h"
#include "trocar/metrics/store.h"

using namespace trocar::metrics;
using namespace trocar::metrics::test;

namespace {

bool contains(const std::string& s, const std::string& part) { return s.find(part) != std::string::npos; }

void sql(const std::string& db, const std::string& statement) {
  sqlite3* h = nullptr;
  REQUIRE(sqlite3_open(db.c_str(), &h) == SQLITE_OK);
  char* err = nullptr;
  const int rc = sqlite3_exec(h, statement.c_str(), nullptr, nullptr, &err);
  INFO((err ? err : ""));
  sqlite3_free(err);
  sqlite3_close(h);
  REQUIRE(rc == SQLITE_OK);
}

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

}  // namespace

TEST_CASE("robust 5: an altered sample-block count cannot wrap the size check", "[robust][store]") {
  // the codec itself: count * 74 wrapping to the blob size (2 + 2^63 samples "fit" 124 bytes)
  std::vector<unsigned char> blob(2 * detail::kPackedSampleBytes, 0);
  std::vector<ToolSample> out;
  const std::int64_t wraps = static_cast<std::int64_t>((std::uint64_t{1} << 63) + 2);
  CHECK_FALSE(detail::unpack_samples(detail::kSampleFormat, blob.data(), blob.size(), wraps, 0, 0, out));
  CHECK_FALSE(detail::unpack_samples(detail::kSampleFormat, blob.data(), blob.size(), -1, 0, 0, out));
  CHECK_FALSE(detail::unpack_samples(detail::kSampleFormat, blob.data(), blob.size(), 2, 0, 300, out));  // instrument column
  CHECK_FALSE(detail::unpack_samples(detail::kSampleFormat, blob.data(), blob.size() - 1, 2, 0, 0, out));
  CHECK_FALSE(detail::unpack_samples(detail::kSampleFormat, nullptr, 0, 1, 0, 0, out));
  CHECK(out.empty());
  CHECK(detail::unpack_samples(detail::kSampleFormat, blob.data(), blob.size(), 2, 0, 1, out));
  CHECK(out.size() == 2);

  // through the store: a row altered in the database file
  TempDir dir;
  const std::string db = dir.file("altered.db");
  const FixtureSession f = record_fixture_session(db, "mallory", 1.0);
  REQUIRE(f.id > 0);
  sql(db, "UPDATE sample_blocks SET count = 148764065110560900 WHERE id = (SELECT min(id) FROM sample_blocks)");
  auto store = Store::open(db);
  REQUIRE(store.ok());
  auto s = store->samples(f.id);
  REQUIRE_FALSE(s.ok());
  CHECK(contains(s.error().message(), "wrong size"));
  ReportRequest req;
  req.session = f.id;
  req.format = ReportFormat::Html;
  CHECK_FALSE(make_report(*store, req).ok());  // an error, not a read past the blob
  sql(db, "UPDATE sample_blocks SET count = -5, instrument = 9999999999");
  CHECK_FALSE(store->samples(f.id).ok());
  // metric instrument and step order columns out of the int range do not wrap
  sql(db, "UPDATE metric_values SET instrument = 4294967297 WHERE rowid = (SELECT min(rowid) FROM metric_values); UPDATE step_results SET ord = -9223372036854775807");
  auto m = store->metrics(f.id);
  REQUIRE(m.ok());
  int clamped = 0;
  for (const auto& x : *m) clamped += x.instrument == (1 << 16);  // not wrapped to 1
  CHECK(clamped == 1);
}

TEST_CASE("robust 5: the JSON and scoring-rules decoders refuse hostile numbers", "[robust][scoring]") {
  for (const char* bad : {"{\"x\": inf}", "{\"x\": -Infinity}", "{\"x\": 1e999}", "{\"x\": 0x10}",
                          "{\"x\": nan}", "{\"x\": 01}", "{\"x\": 1.}", "{\"x\": \"\\uzzzz\"}", "[[[["}) {
    INFO(bad);
    CHECK_FALSE(json::parse(bad, "rules").ok());
  }
  auto v = json::parse(R"({"metrics":[{"metric":"x","instrument":1e300}]})", "rules");
  REQUIRE(v.ok());
  auto r = rules_from_json(*v, "rules");
  REQUIRE_FALSE(r.ok());
  CHECK(contains(r.error().message(), "instrument"));
  auto p = json::parse(R"({"pass_score": 1e300})", "rules");
  REQUIRE(p.ok());
  CHECK_FALSE(rules_from_json(*p, "rules").ok());
  // good rules still round-trip
  auto good = rules_from_json(to_json(fixture_rules()), "rules");
  REQUIRE(good.ok());
  CHECK(good->metrics.size() == fixture_rules().metrics.size());
}

TEST_CASE("robust 6/8: report --out refuses the database, stored control characters are escaped",
          "[robust][report]") {
  const std::string exe = std::string(TROCAR_BINARY_DIR) + "/apps/trocar";
  if (!std::ifstream(exe)) {
    WARN("trocar executable not built; skipping");
    return;
  }
  TempDir dir;
  const std::string db = dir.file("sessions.db");
  const FixtureSession f = record_fixture_session(db, "mallory", 1.0);
  REQUIRE(f.id > 0);
  std::ifstream before_in(db, std::ios::binary);
  const std::string before((std::istreambuf_iterator<char>(before_in)), {});
  std::string out;
  CHECK(run(exe + " report --db " + db + " --out " + db + " 2>&1", out) == 2);
  CHECK(contains(out, "refusing to overwrite"));
  CHECK(run(exe + " report --db " + db + " --out " + dir.path() + "/./sessions.db 2>&1", out) == 2);
  CHECK(run(exe + " report --db " + db + " --out " + db + "-wal 2>&1", out) == 2);
  std::ifstream after_in(db, std::ios::binary);
  const std::string after((std::istreambuf_iterator<char>(after_in)), {});
  CHECK(after.size() >= before.size());
  CHECK(Store::open(db).ok());
  // a stored abort reason with terminal escapes is printed escaped
  sql(db, "UPDATE sessions SET outcome = 'aborted', abort_reason = 'script error: ' || char(27) || '[2J' || char(27) || ']0;owned' || char(7)");
  CHECK(run(exe + " report --db " + db + " --session " + std::to_string(f.id), out) == 0);
  CHECK(out.find('\x1b') == std::string::npos);
  CHECK(out.find('\x07') == std::string::npos);
  CHECK(contains(out, "\\x1b[2J"));
  // a stored reason is one line: a newline in it cannot fake a further report line
  sql(db, "UPDATE sessions SET abort_reason = 'device lost' || char(10) || '  score     FAKE / 100, PASS'");
  CHECK(run(exe + " report --db " + db + " --session " + std::to_string(f.id), out) == 0);
  CHECK(contains(out, "(device lost\\x0a  score     FAKE / 100, PASS)"));
  CHECK_FALSE(contains(out, "\n  score     FAKE"));
}
