// TissueState: everything about one tissue that changes while it is stepped, as flat arrays.
//
// A state is cheap to copy, which is how the stability guard rolls back a failed step and how
// replay and side-by-side runs work. Arrays have the model's node count.
#pragma once

#include <cstdint>
#include <vector>

#include "trocar/tissue_model.h"
#include "trocar/vec3.h"

namespace trocar {

struct TissueState {
  std::vector<Vec3> pos;             // (nnode) m
  std::vector<Vec3> vel;             // (nnode) m/s; for kinematic nodes set by the host
  std::vector<Vec3> force;           // (nnode) N, total force of the last evaluation (output)
  std::vector<Vec3> external_force;  // (nnode) N, applied by the host; kept until it changes it
  double time = 0.0;                 // s, simulated time
  std::uint64_t step_count = 0;
};

/// A state at rest in the model's undeformed configuration, with zero external force.
TissueState make_rest_state(const TissueModel& model);

/// True if every position and velocity is finite.
bool state_is_finite(const TissueState& state);

}  // namespace trocar
