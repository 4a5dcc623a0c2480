// The physics half of `trocar replay`: re-runs a stored session through the scenario with the
// replay device (trocar/session/replay.h) and compares the recomputed metrics with the stored ones.
#pragma once

#include <string>

namespace trocar::app {

/// Prints the comparison; returns kExitOk when every stored metric was reproduced within
/// `rel_tolerance` (absolute floor 1e-6), kExitFailure otherwise or when the replay cannot run.
int replay_through_physics(const std::string& scenario_path, const std::string& data_root, const std::string& db,
                           long session_id, double rel_tolerance);

}  // namespace trocar::app
