// trocar sync --from FILE --to TARGET: uploads a station's finished sessions (metrics/sync.h).
#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include "args.h"
#include "command.h"
#include "json_text.h"

#include "trocar/metrics/store.h"
#include "trocar/metrics/sync.h"
#include "trocar/text_escape.h"

namespace trocar::app {
namespace {

constexpr const char* kUsage =
    "usage: trocar sync --from FILE.db --to TARGET [--json]\n"
    "\n"
    "Copies the finished sessions of a station's database into another one, typically a station\n"
    "that recorded offline into the institution's PostgreSQL server. Re-running copies nothing\n"
    "twice: a session is named by its station id and uuid. Running sessions are left for later.\n"
    "\n"
    "  --from FILE    the station's database (opened read-write when possible, so that a session\n"
    "                 of a killed station is first recovered as aborted)\n"
    "  --to TARGET    the destination: postgresql://user@host/dbname (any libpq connection "
    "string;\n"
    "                 password from ~/.pgpass or PGPASSWORD, never printed), or another file\n"
    "  --json         print {\"copied\", \"already_there\", \"still_running\", "
    "\"samples_copied\"}\n"
    "Exit 0 when every finished session is in the destination, 1 on an error (nothing "
    "half-copied).";

int run_sync(const std::vector<std::string>& argv) {
  Args args("sync", {"--json"}, {"--from", "--to"});
  if (!args.parse(argv)) return usage_error("sync", args.error());
  if (args.help()) {
    std::printf("%s\n", kUsage);
    return kExitOk;
  }
  if (!args.positional().empty())
    return usage_error("sync", "unexpected argument '" + args.positional()[0] + "'");
  const auto from_path = args.get("--from");
  const auto to_path = args.get("--to");
  if (!from_path || from_path->empty()) return usage_error("sync", "--from FILE is required");
  if (!to_path || to_path->empty()) return usage_error("sync", "--to TARGET is required");
  using namespace trocar::metrics;
  if (is_server_target(*from_path) == false) {
    std::error_code ec;
    if (!std::filesystem::exists(*from_path, ec)) {
      std::fprintf(stderr, "trocar sync: %s: no session database here\n",
                   escape_control(*from_path).c_str());
      return kExitFailure;
    }
  }
  auto from = Store::open(*from_path, Store::Mode::ReadWrite);
  if (!from) {
    auto ro = Store::open(*from_path, Store::Mode::ReadOnly);
    if (!ro) {
      std::fprintf(stderr, "trocar sync: %s\n", escape_control(from.error().message()).c_str());
      return kExitFailure;
    }
    from = std::move(ro);
  }
  auto to = Store::open(*to_path, Store::Mode::ReadWrite);
  if (!to) {
    std::fprintf(stderr, "trocar sync: %s\n", escape_control(to.error().message()).c_str());
    return kExitFailure;
  }
  const bool json = args.has("--json");
  auto rep = sync_sessions(*from, *to, [&](const std::string& line) {
    if (!json) std::printf("%s\n", escape_control(line).c_str());
  });
  if (!rep) {
    std::fprintf(stderr, "trocar sync: %s\n", escape_control(rep.error().message()).c_str());
    return kExitFailure;
  }
  if (json) {
    std::printf(
        "{\"from\": \"%s\", \"to\": \"%s\", \"copied\": %d, \"already_there\": %d, "
        "\"still_running\": %d, "
        "\"samples_copied\": %lld}\n",
        json_escape(from->path()).c_str(), json_escape(to->path()).c_str(), rep->copied,
        rep->already_there, rep->still_running, static_cast<long long>(rep->samples_copied));
  } else {
    std::printf(
        "%s -> %s: %d copied, %d already there, %d still running (not copied), %lld samples\n",
        escape_control(from->path()).c_str(), escape_control(to->path()).c_str(), rep->copied,
        rep->already_there, rep->still_running, static_cast<long long>(rep->samples_copied));
  }
  return kExitOk;
}

CommandRegistration reg{"sync", "upload a station's sessions to another store (e.g. PostgreSQL)",
                        kUsage, &run_sync};

}  // namespace
}  // namespace trocar::app
