// Bridge from the world's tip-space force model to the haptic loop's device-space model.
//
// World::force_model() gives F(tip) = f0 + K (tip - x0) at the instrument tip, in world axes. The
// device moves the handle through the fulcrum: tip = fulcrum_tip(def, device_position). With
// J = d tip / d device (3x3, evaluated at the current input), virtual work gives the force the
// device must render and its stiffness:
//   F_device = J^T f0,   K_device = J^T K J.
// The lever of the port (mirroring and scaling) is inside J, so a force at the tip is felt
// reversed laterally and scaled by the inside/outside length ratio, as with a real instrument.
#pragma once

#include "trocar/haptics/local_model.h"
#include "trocar/world.h"

namespace trocar {

/// Device-space model for one instrument: x0 = the instrument's current handle_offset input, v0 its
/// handle_velocity, t0 = `loop_time` (s, the haptic loop clock the host stamps), sequence = the
/// world step count. Coupling terms are zero (the world's instruments are kinematic). flags has
/// kModelBad when `step_flags` reports trouble and kModelNoForce when there is no contact or grasp.
haptics::LocalForceModel device_force_model(const World& world, InstrumentId id, double loop_time,
                                            std::uint32_t step_flags = kStepOk);

/// J = d tip / d handle_offset (row-major 3x3) at `handle_offset`, by central differences of
/// fulcrum_tip().
haptics::Mat3 fulcrum_jacobian(const InstrumentDef& def, const Vec3& handle_offset);

}  // namespace trocar
