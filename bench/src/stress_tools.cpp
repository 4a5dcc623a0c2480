// The tool-input part of the hard-case catalogue (see trocar/bench/stress.h): what a trainee's
// device can throw at the engine through the World's instrument input and the haptic core.
//   tool-pose-jump      a 10 cm jump of the tip in one 1 ms tick (through a block, and across it)
//   tool-nan-pose       NaN and Inf poses, rejected by World::set_instrument_input (bit-identical
//                       to a control run) and by the haptic core's input path
//   tool-frozen-device  the same pose for 3 s while grasping: the tissue settles, nothing drifts
//   haptic-10x-force    10x the device's maximum force (and stiffness, and a NaN / flagged model)
//                       through HapticCore: clamp, rate limit, fade
// World rows use the tissue energy (kinetic + elastic; gravity off). The tool is kinematic and its
// contact work is not observable from outside the world, so the energy put in is taken as the peak
// tissue energy while the tool moves (plus 20 ms), and afterwards, with the tool held still (a
// passive system), the energy must never rise above that plus 5%.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>
#include <limits>
#include <string>
#include <utility>

#include "trocar/bench/stress.h"
#include "trocar/energy.h"
#include "trocar/haptics/haptic_core.h"
#include "trocar/mesh_builders.h"
#include "trocar/world.h"
#include "trocar/world_haptics.h"

namespace trocar::bench {
namespace {

constexpr double kTick = 1e-3;     // s, the world step of a session
constexpr double kMaxSpeed = 20.0; // m/s, the StepGuard's default speed limit: above it is a blow-up

std::string sci(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.3g", v);
  return buf;
}

// 7 x 7 x 3 nodes at 1 cm (6 x 6 x 2 cm), top face at z = 0, bottom layer pinned; k = 40 N/m,
// 1 g nodes, node damping 0.03 N s/m (the world tests' block).
TissueModel tool_block() {
  CubicLatticeDef c;
  c.nx = c.ny = 7;
  c.nz = 3;
  c.spacing = 0.01;
  TissueModel m = build_cubic_lattice(c).value();
  m.name = "block";
  for (double& k : m.spring_stiffness) k = 40.0;
  for (double& d : m.spring_damping) d = 0.0;
  for (double& x : m.node_mass) x = 1e-3;
  for (double& d : m.node_damping) d = 0.03;
  for (std::size_t i = 0; i < m.node_rest_pos.size(); ++i) {
    Vec3& p = m.node_rest_pos[i];
    p += Vec3{-0.03, -0.03, -0.02};
    if (p.z < -0.02 + 1e-9) m.node_kind[i] = NodeKind::kPinned;
  }
  return m;
}

World tool_world(Integrator integ, const Vec3& tip) {
  WorldDef def;
  def.gravity = Vec3{0.0, 0.0, 0.0};
  TissueDef t;
  t.name = "block";
  t.model = tool_block();
  t.settings.integrator = integ;
  t.settings.substeps = integ == Integrator::kImplicitEuler ? 1 : 4;
  def.tissues.push_back(std::move(t));
  InstrumentDef g;
  g.name = "grasper";
  g.port = Vec3{0.0, 0.0, 0.10};
  g.initial_tip = tip;
  def.instruments.push_back(g);
  return std::move(create_world(std::move(def)).value());
}

struct WorldProbe {
  double energy = 0.0;      // J, kinetic + elastic
  double max_disp = 0.0;    // m
  double max_speed = 0.0;   // m/s
  bool finite = true;
};

WorldProbe probe(const World& w, TissueId t) {
  const TissueModel& m = w.tissue_model(t);
  const TissueState& s = w.tissue_state(t);
  WorldProbe p;
  p.finite = state_is_finite(s);
  StepInputs in;
  in.gravity = Vec3{0.0, 0.0, 0.0};
  const EnergyReport e = compute_energy(m, s, in);
  p.energy = e.kinetic + e.elastic;
  for (std::size_t i = 0; i < s.pos.size(); ++i) {
    p.max_disp = std::max(p.max_disp, norm(s.pos[i] - m.node_rest_pos[i]));
    p.max_speed = std::max(p.max_speed, norm(s.vel[i]));
  }
  return p;
}

// Moves the tip towards `target` at <= `speed` m/s for `ticks` ticks.
void approach(World& w, InstrumentId id, const Vec3& target, bool closed, int ticks, double speed,
              const std::function<void()>& each = {}) {
  for (int i = 0; i < ticks; ++i) {
    const Vec3 now = w.instrument_tip(id);
    const Vec3 d = target - now;
    const double n = norm(d), step_len = speed * kTick;
    const Vec3 next = n > step_len ? now + d * (step_len / n) : target;
    w.set_instrument_input(id, w.input_for_tip(id, next, 0.0, closed));
    w.step(kTick);
    if (each) each();
  }
}

// ---- tool-pose-jump ----

void pose_jump(std::vector<StressRow>& out) {
  struct Jump {
    const char* label;
    Vec3 start, approach_to, end;
  };
  // down: from 5 cm above the top straight through the block (the shaft ends inside it);
  // lateral: pressed 3 mm into the top near one edge, then 10 cm across and past the other edge
  const Jump jumps[] = {{"down", {0.0, 0.0, 0.05}, {0.0, 0.0, 0.05}, {0.0, 0.0, -0.05}},
                        {"lateral", {-0.03, 0.0, 0.01}, {-0.03, 0.0, -0.003}, {0.07, 0.0, -0.003}}};
  for (const Jump& j : jumps) {
    for (Integrator integ : {Integrator::kSymplecticEuler, Integrator::kImplicitEuler}) {
      World w = tool_world(integ, j.start);
      const InstrumentId tool = w.find_instrument("grasper");
      const TissueId block = w.find_tissue("block");
      StressRow row;
      row.case_name = "tool-pose-jump";
      row.integrator = std::string(integrator_name(integ)) + "/" + j.label;
      row.displacement_bound = 0.06;  // the block's width
      double e_in = 0.0, worst = 0.0, vmax = 0.0;
      std::uint32_t flags = 0;
      bool finite = true;
      const auto track = [&](bool input_window) {
        const WorldProbe p = probe(w, block);
        finite = finite && p.finite;
        vmax = std::max(vmax, p.max_speed);
        row.max_displacement = std::max(row.max_displacement, p.max_disp);
        if (input_window) e_in = std::max(e_in, p.energy);
        else worst = std::max(worst, p.energy / (1.05 * e_in + 1e-9));
        ++row.steps;
      };
      approach(w, tool, j.approach_to, false, 200, 0.05, [&] { track(true); });
      const Vec3 before = w.instrument_tip(tool);
      w.set_instrument_input(tool, w.input_for_tip(tool, j.end, 0.0, false));
      const WorldStepReport jr = w.step(kTick);
      flags |= jr.flags;
      const double jump = norm(w.instrument_tip(tool) - before);
      track(true);
      for (int n = 0; n < 1000; ++n) {
        flags |= w.step(kTick).flags;
        track(n < 20);
      }
      row.nan_seen = !finite || (flags & kStepNonFinite);
      row.energy_ratio = worst;
      row.recovered = finite && !(flags & kStepNonFinite) && vmax < kMaxSpeed && jump > 0.099;
      row.pass = row.recovered && worst <= 1.0 && row.max_displacement <= row.displacement_bound;
      row.note = "tip jumped " + std::to_string(jump * 1e3) + " mm in one tick (" +
                 std::to_string(jr.substeps) + " collision sub-steps), then held 1 s; peak node speed " +
                 std::to_string(vmax) + " m/s (limit " + std::to_string(kMaxSpeed) +
                 "); energy in = peak tissue energy up to 20 ms after the jump " +
                 std::to_string(e_in * 1e3) + " mJ, tolerance 5%";
      out.push_back(row);
    }
  }
}

// ---- tool-nan-pose ----

// A control world and a world that, on every 7th tick, is also sent a bad input after the good
// one: NaN, +Inf, -Inf in the handle offset, a NaN roll. The world must reject each (its input
// stays the good one) so both runs stay bit-identical (state_hash) all along.
void nan_pose_world(std::vector<StressRow>& out) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  for (Integrator integ : {Integrator::kSymplecticEuler, Integrator::kImplicitEuler}) {
    World a = tool_world(integ, {0.0, 0.0, 0.01});
    World b = tool_world(integ, {0.0, 0.0, 0.01});
    const InstrumentId ta = a.find_instrument("grasper"), tb = b.find_instrument("grasper");
    const TissueId block = b.find_tissue("block");
    StressRow row;
    row.case_name = "tool-nan-pose";
    row.integrator = std::string(integrator_name(integ)) + "/world";
    row.displacement_bound = 0.02;
    int bad_sent = 0, bad_accepted = 0, hash_mismatch = 0;
    double worst = 0.0;
    bool finite = true;
    std::uint32_t flags = 0;
    for (int n = 0; n < 600; ++n) {
      // press 5 mm in, grasp, lift, release: contact, grasp springs and release all see bad input
      const double z = n < 200 ? 0.01 - 0.015 * n / 200.0 : (n < 400 ? -0.005 + 0.015 * (n - 200) / 200.0 : 0.01);
      const bool closed = n >= 200 && n < 400;
      const InstrumentInput good = a.input_for_tip(ta, {0.0, 0.0, z}, 0.0, closed);
      a.set_instrument_input(ta, good);
      b.set_instrument_input(tb, good);
      if (n % 7 == 3) {
        InstrumentInput bad = good;
        switch ((n / 7) % 4) {
          case 0: bad.handle_offset.x = nan; break;
          case 1: bad.handle_offset.y = inf; break;
          case 2: bad.handle_offset.z = -inf; break;
          default: bad.roll = nan; break;
        }
        b.set_instrument_input(tb, bad);
        ++bad_sent;
        const InstrumentInput& now = b.instrument_input(tb);
        if (!is_finite(now.handle_offset) || !std::isfinite(now.roll)) ++bad_accepted;
      }
      a.step(kTick);
      flags |= b.step(kTick).flags;
      if (a.state_hash() != b.state_hash()) ++hash_mismatch;
      const WorldProbe pa = probe(a, a.find_tissue("block")), pb = probe(b, block);
      finite = finite && pb.finite && is_finite(b.instrument_tip(tb));
      worst = std::max(worst, pb.energy / (pa.energy * (1.0 + 1e-9) + 1e-12));
      row.max_displacement = std::max(row.max_displacement, pb.max_disp);
      ++row.steps;
    }
    row.nan_seen = bad_accepted > 0 || !finite;
    row.energy_ratio = worst;
    row.recovered = finite && !(flags & kStepNonFinite);
    row.pass = row.recovered && bad_accepted == 0 && hash_mismatch == 0 && worst <= 1.0 &&
               row.max_displacement <= row.displacement_bound;
    row.note = std::to_string(bad_sent) + " NaN/Inf inputs sent, " + std::to_string(bad_accepted) +
               " accepted, " + std::to_string(hash_mismatch) +
               " ticks where the state hash differs from the control run; energy ratio = "
               "E / E(control)";
    out.push_back(row);
  }
}

// The haptic side of bad input: non-finite device readings are ignored by HapticCore (the previous
// reading is used), and a NaN handle velocity that reaches the world's device force model makes a
// non-finite model, which the core fades out instead of sending.
void nan_pose_haptic(std::vector<StressRow>& out) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  World w = tool_world(Integrator::kSymplecticEuler, {0.0, 0.0, 0.01});
  const InstrumentId tool = w.find_instrument("grasper");
  haptics::HapticSettings hs;
  haptics::HapticCore core(hs);
  StressRow row;
  row.case_name = "tool-nan-pose";
  row.integrator = "haptic-core";
  row.displacement_bound = hs.limits.max_force * (1.0 + 1e-12);  // relative round-off of the clamp
  int bad_inputs = 0, flagged_inputs = 0, bad_velocity_models = 0;
  bool finite = true;
  double max_rate = 0.0;
  Vec3 prev;
  for (int n = 0; n < 600; ++n) {
    const double z = n < 300 ? 0.01 - 0.015 * n / 300.0 : -0.005;  // press 5 mm in and hold
    InstrumentInput in = w.input_for_tip(tool, {0.0, 0.0, z}, 0.0, false);
    if (n % 50 == 25) in.handle_velocity.x = nan;  // accepted by the world (informational field)
    w.set_instrument_input(tool, in);
    w.step(kTick);
    const double now = n * hs.period;
    const haptics::LocalForceModel model = device_force_model(w, tool, now);
    if (!haptics::model_is_finite(model)) ++bad_velocity_models;
    haptics::DeviceInput reading;
    reading.time = now;
    reading.position = w.instrument_input(tool).handle_offset;
    if (n % 9 == 4) {
      reading.position = (n / 9) % 2 ? Vec3{nan, 0.0, 0.0} : Vec3{0.0, inf, 0.0};
      ++bad_inputs;
    }
    const haptics::TickResult t = core.tick(now, haptics::DeviceStatus::kOk, reading, model);
    if (t.flags & haptics::kTickBadInput) ++flagged_inputs;
    const Vec3 f = t.output.force;
    finite = finite && is_finite(f) && is_finite(t.input.position);
    row.max_displacement = std::max(row.max_displacement, norm(f));
    max_rate = std::max(max_rate, norm(f - prev) / hs.period);
    prev = f;
    ++row.steps;
  }
  row.nan_seen = !finite;
  // the energy column holds the largest force change over the rate limit for this row
  row.energy_ratio = max_rate / (hs.limits.max_force_rate * (1.0 + 1e-9));  // round-off of dF / T
  row.recovered = finite && flagged_inputs == bad_inputs;
  row.pass = row.recovered && row.max_displacement <= row.displacement_bound && row.energy_ratio <= 1.0;
  row.note = "columns: max disp = max |F| sent (N) vs the device's max force; energy ratio = max "
             "|dF/dt| / max_force_rate; " + std::to_string(bad_inputs) +
             " NaN/Inf readings, " + std::to_string(flagged_inputs) + " flagged bad-input; " +
             std::to_string(bad_velocity_models) +
             " non-finite device models from a NaN handle_velocity the world accepted (faded)";
  out.push_back(row);
}

void nan_pose(std::vector<StressRow>& out) {
  nan_pose_world(out);
  nan_pose_haptic(out);
}

// ---- tool-frozen-device ----

// Grasp the block's top centre, lift 1 cm, then the device sends the same pose for 3 s.
void frozen_device(std::vector<StressRow>& out) {
  for (Integrator integ : {Integrator::kSymplecticEuler, Integrator::kImplicitEuler}) {
    World w = tool_world(integ, {0.0, 0.0, 0.01});
    const InstrumentId tool = w.find_instrument("grasper");
    const TissueId block = w.find_tissue("block");
    StressRow row;
    row.case_name = "tool-frozen-device";
    row.integrator = integrator_name(integ);
    row.displacement_bound = 0.02;
    bool finite = true;
    std::uint32_t flags = 0;
    const auto track = [&] {
      const WorldProbe p = probe(w, block);
      finite = finite && p.finite;
      row.max_displacement = std::max(row.max_displacement, p.max_disp);
      ++row.steps;
    };
    approach(w, tool, {0.0, 0.0, 0.0}, false, 100, 0.1, track);
    // close the jaws where they are, then lift 1 cm at 0.1 m/s
    w.set_instrument_input(tool, w.input_for_tip(tool, w.instrument_tip(tool), 0.0, true));
    flags |= w.step(kTick).flags;
    track();
    const int held = w.grasped_count(tool);
    approach(w, tool, {0.0, 0.0, 0.01}, true, 150, 0.1, track);
    // frozen: one input, 3000 ticks
    const InstrumentInput frozen = w.instrument_input(tool);
    double e_ref = 0.0, worst = 0.0, drift = 0.0, e_end = 0.0;
    std::vector<Vec3> at2s;
    for (int n = 0; n < 3000; ++n) {
      w.set_instrument_input(tool, frozen);
      flags |= w.step(kTick).flags;
      track();
      const WorldProbe p = probe(w, block);
      if (n == 999) e_ref = p.energy;  // settled for 1 s: the reference
      if (n > 999) worst = std::max(worst, p.energy / (1.01 * e_ref + 1e-9));
      if (n == 1999) at2s = w.tissue_state(block).pos;
      if (n > 1999)
        for (std::size_t i = 0; i < at2s.size(); ++i)
          drift = std::max(drift, norm(w.tissue_state(block).pos[i] - at2s[i]));
      e_end = p.energy;
    }
    StepInputs in;
    in.gravity = Vec3{0.0, 0.0, 0.0};
    const double ke = compute_energy(w.tissue_model(block), w.tissue_state(block), in).kinetic;
    row.nan_seen = !finite || (flags & kStepNonFinite);
    row.energy_ratio = worst;
    row.recovered = finite && !(flags & kStepNonFinite) && held > 0 && w.grasped_count(tool) == held &&
                    drift < 1e-5 && ke < 1e-9;
    row.pass = row.recovered && worst <= 1.0 && row.max_displacement <= row.displacement_bound;
    row.note = std::to_string(held) + " nodes grasped and still held after 3 s of one pose; drift "
               "over the last second " + sci(drift * 1e6) + " um (limit 10 um); final "
               "kinetic energy " + sci(ke) + " J; energy after 1 s never above 1.01 x "
               "its value then (" + std::to_string(e_ref * 1e3) + " mJ, end " +
               std::to_string(e_end * 1e3) + " mJ)";
    out.push_back(row);
  }
}

// ---- haptic-10x-force ----

// A published model asking for 10x the device's maximum force with 10x its stiffness while the
// device moves; at 0.4 s a model flagged bad, at 0.6 s a model with a NaN force, good again after.
void haptic_10x(std::vector<StressRow>& out) {
  for (haptics::ForceMode mode : {haptics::ForceMode::kLocalLinear, haptics::ForceMode::kZeroOrderHold}) {
    haptics::HapticSettings hs;
    hs.mode = mode;
    haptics::HapticCore core(hs);
    const haptics::DeviceLimits lim = hs.limits;
    StressRow row;
    row.case_name = "haptic-10x-force";
    row.integrator = mode == haptics::ForceMode::kLocalLinear ? "haptic-local-linear" : "haptic-zero-order-hold";
    row.displacement_bound = lim.max_force * (1.0 + 1e-12);  // relative round-off of the clamp
    bool finite = true, fade_monotone = true;
    double max_rate = 0.0, zero_after_bad = -1.0, zero_after_nan = -1.0;
    int clamped = 0;
    Vec3 prev;
    bool prev_fading = false;
    for (int n = 0; n < 1000; ++n) {
      const double now = n * hs.period;
      haptics::DeviceInput in;
      in.time = now;
      in.position = Vec3{0.02 * std::sin(6.0 * now), 0.01 * std::cos(4.0 * now), 0.0};
      in.linear_velocity = Vec3{0.12 * std::cos(6.0 * now), -0.04 * std::sin(4.0 * now), 0.0};
      haptics::LocalForceModel m;
      m.sequence = static_cast<std::uint64_t>(n + 1);
      m.t0 = now;
      m.x0 = Vec3{};
      m.f0 = Vec3{0.0, 0.6, -0.8} * (10.0 * lim.max_force);
      m.stiffness = haptics::Mat3::diagonal(-10.0 * lim.max_stiffness);
      if (n >= 400 && n < 450) m.flags = haptics::kModelBad;
      if (n >= 600 && n < 650) m.f0.x = std::numeric_limits<double>::quiet_NaN();
      const haptics::TickResult t = core.tick(now, haptics::DeviceStatus::kOk, in, m);
      const Vec3 f = t.output.force;
      finite = finite && is_finite(f) && is_finite(t.output.torque);
      if (t.flags & haptics::kTickClamped) ++clamped;
      const bool fading = (t.flags & (haptics::kTickBadModel | haptics::kTickStalled)) != 0;
      if (fading && prev_fading && norm(f) > norm(prev) * (1.0 + 1e-12) + 1e-12) fade_monotone = false;
      // the fade is exempt from the rate limit (moving to zero is safe); everything else is not
      if (!fading) max_rate = std::max(max_rate, norm(f - prev) / hs.period);
      if (n >= 400 && zero_after_bad < 0.0 && norm(f) == 0.0) zero_after_bad = now - 0.4;
      if (n >= 600 && zero_after_nan < 0.0 && norm(f) == 0.0) zero_after_nan = now - 0.6;
      row.max_displacement = std::max(row.max_displacement, norm(f));
      prev = f;
      prev_fading = fading;
      ++row.steps;
    }
    const double fade_limit = hs.fade_time + 2.0 * hs.period;
    row.nan_seen = !finite;
    row.energy_ratio = max_rate / (lim.max_force_rate * (1.0 + 1e-9));  // round-off of dF / T
    row.recovered = finite && fade_monotone && zero_after_bad >= 0.0 && zero_after_bad <= fade_limit &&
                    zero_after_nan >= 0.0 && zero_after_nan <= fade_limit && clamped > 0;
    row.pass = row.recovered && row.max_displacement <= row.displacement_bound && row.energy_ratio <= 1.0;
    row.note = "columns: max disp = max |F| sent (N) vs max_force " + std::to_string(lim.max_force) +
               " N; energy ratio = max |dF/dt| outside fades / max_force_rate " +
               std::to_string(lim.max_force_rate) + " N/s; " + std::to_string(clamped) +
               " ticks clamped; flagged model faded to zero in " +
               std::to_string(zero_after_bad * 1e3) + " ms, NaN model in " +
               std::to_string(zero_after_nan * 1e3) + " ms (limit " + std::to_string(fade_limit * 1e3) +
               " ms)" + (fade_monotone ? "" : "; fade NOT monotone");
    out.push_back(row);
  }
}

StressCaseRegistration r1{{"tool-pose-jump", "instrument tip jumps 10 cm in one tick (world)", &pose_jump}};
StressCaseRegistration r2{{"tool-nan-pose", "NaN and Inf poses into the world and the haptic core", &nan_pose}};
StressCaseRegistration r3{{"tool-frozen-device", "the same device pose for 3 s while grasping", &frozen_device}};
StressCaseRegistration r4{{"haptic-10x-force", "10x the device's max force through the haptic core", &haptic_10x}};

}  // namespace
}  // namespace trocar::bench
