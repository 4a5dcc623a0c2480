// evaluate_session: the end-of-session pass. Reads a finished session back from the store,
// computes the built-in metrics with the metric settings stored with it, scores them (plus any
// scenario metrics already stored) with the scoring rules stored with it, and writes both.
// Because it uses only what the session row holds, re-running it on an old session reproduces
// its score even after the scenario's rules changed.
#pragma once

#include <cstdint>

#include "trocar/metrics/scoring.h"
#include "trocar/metrics/store.h"

namespace trocar::metrics {

Result<ScoreResult> evaluate_session(Store& store, std::int64_t session);

}  // namespace trocar::metrics
