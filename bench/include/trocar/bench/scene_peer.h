// The peer of `trocar bench scene`: Bullet's classic soft body (btSoftBody) stepping the same
// meshes as a scene's tissues (same nodes, masses, pinned nodes and one link per spring), so its
// step time can be set against Trocar's at equal node count.
#pragma once

#include <vector>

#include "trocar/tissue_model.h"

namespace trocar::bench {

struct PeerStepTime {
  int nodes = 0, links = 0;
  double median_s = 0.0, p99_s = 0.0;  // wall time per 1 ms step
  int steps = 0;
};

/// Steps btSoftBody copies of `models` (one soft body each, in one btSoftRigidDynamicsWorld, gravity
/// on, no rigid bodies) for `steps` steps of `dt` (one internal step each, 10 position iterations,
/// kLST = 1) and times every step.
PeerStepTime bullet_softbody_step_time(const std::vector<const TissueModel*>& models, int steps,
                                       double dt = 1e-3);

}  // namespace trocar::bench
