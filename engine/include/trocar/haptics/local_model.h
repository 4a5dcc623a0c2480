// LocalForceModel: what physics publishes to the haptic loop after every physics step.
//
// Physics runs at 100-1000 Hz; the device needs a force every 1 ms. Instead of holding the last
// force (zero-order hold), physics sends a first-order model of the force about the device state it
// used (the OpenSurgSim design):
//     F(x, v) = F0 + K (x - x0) + D (v - v0)                            local linear model
//             + kc (p0 + vp (t - t0) - x) + bc (vp - v)                virtual coupling to the proxy
// K = dF/dx (N/m) and D = dF/dv (N*s/m) are 3x3 Jacobians; they are negative semi-definite for a
// passive environment. The coupling term is the spring-damper between the device and the tool proxy
// physics simulates (the proxy moves with its published velocity between updates). A physics side
// that folds the coupling into F0/K/D sets kc = bc = 0. Torque is held (zero-order) between steps.
//
// The struct is plain data (trivially copyable): it crosses threads through a Seqlock.
#pragma once

#include <cstdint>

#include "trocar/vec3.h"

namespace trocar::haptics {

/// Row-major 3x3 matrix: the engine's one Mat3 (trocar/vec3.h).
using trocar::Mat3;

enum ModelFlags : std::uint32_t {
  kModelOk = 0,
  kModelBad = 1u << 0,     ///< physics says this state is not trustworthy (e.g. kStepNonFinite)
  kModelNoForce = 1u << 1  ///< tool not in contact and uncoupled; F is zero by construction
};

struct LocalForceModel {
  std::uint64_t sequence = 0;  // physics step counter; 0 = nothing published yet
  double t0 = 0.0;             // s, loop clock at which physics evaluated the model
  Vec3 x0;                     // m, device position used by that physics step
  Vec3 v0;                     // m/s, device velocity used by that physics step
  Vec3 f0;                     // N, force on the device at (x0, v0)
  Mat3 stiffness;              // K, N/m
  Mat3 damping;                // D, N*s/m
  Vec3 proxy_position;         // m, tool proxy at t0
  Vec3 proxy_velocity;         // m/s
  double coupling_stiffness = 0.0;  // kc, N/m
  double coupling_damping = 0.0;    // bc, N*s/m
  Vec3 torque;                 // N*m, held
  std::uint32_t flags = kModelOk;
};

/// The force the model gives at loop time t and device state (x, v): the formula above.
Vec3 evaluate_linear(const LocalForceModel& model, double t, const Vec3& x, const Vec3& v);

/// The force at the model's own instant (t0, x0, v0): what a zero-order hold keeps until the next
/// physics step, and what the linear model reproduces at the update instant.
Vec3 evaluate_hold(const LocalForceModel& model);

/// True if every number in the model is finite.
bool model_is_finite(const LocalForceModel& model);

}  // namespace trocar::haptics
