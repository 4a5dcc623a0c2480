// sync_sessions: copies the finished sessions of one store into another (trocar sync), e.g. a
// station's SQLite file into the institution's PostgreSQL server after it was offline.
//
// Idempotent: a session is named by (station, uuid) everywhere, and the target's unique index on
// that pair decides, so re-running copies nothing twice, even with two syncs at once. Each session
// is copied in one transaction: a sync stopped half-way leaves whole sessions or none. Running
// sessions are left for a later sync (a killed station's session is recovered as aborted when the
// source is opened read-write, and copied then).
#pragma once

#include <cstdint>
#include <functional>
#include <string>

#include "trocar/metrics/store.h"

namespace trocar::metrics {

struct SyncReport {
  int copied = 0;         // sessions new in the target
  int already_there = 0;  // (station, uuid) was in the target before
  int still_running = 0;  // not finished in the source: not copied
  std::int64_t samples_copied = 0;
};

/// `progress` (may be empty) gets one line per session copied or skipped.
Result<SyncReport> sync_sessions(Store& from, Store& to,
                                 const std::function<void(const std::string&)>& progress = {});

}  // namespace trocar::metrics
