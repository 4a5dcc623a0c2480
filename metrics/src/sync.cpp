// sync_sessions (sync.h): session by session, looked up by (station, uuid) before it is read, so
// a re-run reads nothing it does not copy.
#include "trocar/metrics/sync.h"

namespace trocar::metrics {

Result<SyncReport> sync_sessions(Store& from, Store& to,
                                 const std::function<void(const std::string&)>& progress) {
  SyncReport rep;
  auto list = from.sessions();
  if (!list) return list.error();
  auto say = [&](const std::string& line) {
    if (progress) progress(line);
  };
  for (const SessionInfo& s : *list) {
    const std::string name =
        "session " + std::to_string(s.id) + " (" + s.trainee + ", " + s.scenario + ")";
    if (s.outcome == "running") {
      ++rep.still_running;
      say(name + ": still running, not copied");
      continue;
    }
    auto found = to.find_session(s.station, s.uuid);
    if (!found) return found.error();
    if (*found) {
      ++rep.already_there;
      continue;
    }
    auto rec = from.export_session(s.id);
    if (!rec) return rec.error();
    auto id = to.import_session(*rec);
    if (!id) return id.error();
    if (!*id) {  // another sync copied it between the look-up and now
      ++rep.already_there;
      continue;
    }
    ++rep.copied;
    for (const auto& b : rec->blocks) rep.samples_copied += b.count;
    say(name + ": copied as session " + std::to_string(**id));
  }
  return rep;
}

}  // namespace trocar::metrics
