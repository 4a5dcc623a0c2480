#include "stress_runner.h"

#include <algorithm>
#include <cmath>

#include "trocar/energy.h"
#include "trocar/mesh_builders.h"
#include "trocar/stable_step.h"

namespace trocar::bench {

TissueModel stress_lattice(int nx, int ny, int nz, double spacing, double k, double m,
                           double node_damping, double spring_damping) {
  CubicLatticeDef def;
  def.nx = nx;
  def.ny = ny;
  def.nz = nz;
  def.spacing = spacing;
  TissueModel model = build_cubic_lattice(def).value();
  model.name = "lattice";
  for (std::size_t i = 0; i < model.node_rest_pos.size(); ++i) {
    model.node_mass[i] = m;
    model.node_damping[i] = node_damping;
  }
  for (std::size_t e = 0; e < model.spring_nodes.size(); ++e) {
    model.spring_stiffness[e] = k;
    model.spring_damping[e] = spring_damping;
  }
  return model;
}

namespace {
// work on the body by external forces (free nodes) and by drivers of kinematic nodes, J
double work_in(const TissueModel& model, const TissueState& before, const TissueState& after,
               const Vec3& gravity) {
  double w = 0.0;
  for (std::size_t i = 0; i < after.pos.size(); ++i) {
    const Vec3 dx = after.pos[i] - before.pos[i];
    if (model.node_kind[i] == NodeKind::kFree)
      w += dot(after.external_force[i], dx);
    else if (model.node_kind[i] == NodeKind::kKinematic)
      // the driver holds the node against the body's spring forces (gravity on a driven node is
      // the driver's business, not the body's energy)
      w -= dot((before.force[i] + after.force[i]) * 0.5 - gravity * model.node_mass[i], dx);
  }
  return w;
}
}  // namespace

StressRow run_stress(StressSpec spec) {
  StressRow row;
  row.case_name = spec.case_name;
  row.integrator = spec.integrator_label.empty() ? integrator_name(spec.settings.integrator)
                                                 : spec.integrator_label;
  row.displacement_bound = spec.displacement_bound;
  row.note = spec.note;
  TissueModel& model = spec.model;
  TissueState& state = spec.state;
  if (state.pos.empty()) state = make_rest_state(model);
  StepWorkspace ws;
  StepGuard guard(model, spec.guard);
  // energies are measured relative to the initial gravitational potential
  const EnergyReport e0r = compute_energy(model, state, spec.inputs);
  const double grav0 = e0r.gravity;
  const double e0 = e0r.kinetic + e0r.elastic;
  double work = 0.0, worst_ratio = 0.0, scale = 0.0;
  // Relative energy tolerance of the integrator on the stiffest mode (linear-oscillator bounds of
  // the measured energy's oscillation): symplectic Euler omega h / 2, velocity Verlet
  // (omega h)^2 / 4; 1% for the dissipative schemes (covers the trapezoid estimate of driver work).
  const double omega =
      estimate_stable_step(model, state, spec.inputs, Integrator::kSymplecticEuler,
                           StableStepMethod::kPowerIteration).omega_max;
  const double h = spec.settings.dt / std::max(1, spec.settings.substeps);
  row.dt = h;
  row.stable_dt = estimate_stable_step(model, state, spec.inputs, spec.settings.integrator,
                                       StableStepMethod::kPowerIteration).dt_max;
  double tol_rel = 0.01;
  // capped at omega h = 1: a run that needs more is not one we call stable
  const double wh = std::min(1.0, omega * h);
  if (spec.settings.integrator == Integrator::kSymplecticEuler) tol_rel = std::max(tol_rel, 0.5 * wh);
  if (spec.settings.integrator == Integrator::kVelocityVerlet) tol_rel = std::max(tol_rel, 0.25 * wh * wh);
  // forces at the start, for the driver-work trapezoid
  compute_forces(model, state.pos, state.vel, state.external_force, spec.inputs, state.force);
  TissueState before = state;
  std::string first_intervention;
  for (long n = 0; n < spec.steps; ++n) {
    if (spec.drive) spec.drive(n, model, state);
    before.pos.assign(state.pos.begin(), state.pos.end());
    compute_forces(model, state.pos, state.vel, state.external_force, spec.inputs, before.force);
    before.external_force.assign(state.external_force.begin(), state.external_force.end());
    if (spec.guarded) {
      const GuardReport g = guard.step(model, state, spec.inputs, spec.settings, ws);
      if (g.action != GuardAction::kNone) {
        if (row.guard_interventions == 0)
          first_intervention = "first guard action at step " + std::to_string(n) + ": " +
                               guard_action_name(g.action) + " (cause " + std::to_string(g.cause) +
                               ", dE " + std::to_string(g.energy_after - g.energy_before) +
                               " J, work " + std::to_string(g.external_work) + " J, vmax " +
                               std::to_string(g.max_speed) + " m/s)";
        ++row.guard_interventions;
      }
      if (g.cause & kGuardNonFinite) row.nan_seen = true;
    } else {
      const StepReport r = step(model, state, spec.inputs, spec.settings, ws);
      if (r.flags & kStepNonFinite) row.nan_seen = true;
    }
    if (!state_is_finite(state)) {
      row.nan_seen = true;
      row.recovered = false;
      row.steps = n + 1;
      break;
    }
    work += work_in(model, before, state, spec.inputs.gravity);
    const EnergyReport e = compute_energy(model, state, spec.inputs);
    const double now = e.kinetic + e.elastic + (e.gravity - grav0);
    scale = std::max(scale, e.kinetic + std::abs(e.elastic) + std::abs(e.gravity - grav0) + std::abs(work));
    const double budget = e0 + work + tol_rel * scale + spec.energy_tolerance;
    worst_ratio = std::max(worst_ratio, budget > 0.0 ? now / budget : (now > 0.0 ? 1e9 : 0.0));
    for (std::size_t i = 0; i < state.pos.size(); ++i)
      row.max_displacement = std::max(row.max_displacement, norm(state.pos[i] - model.node_rest_pos[i]));
    row.steps = n + 1;
  }
  row.energy_ratio = worst_ratio;
  row.note += (row.note.empty() ? "" : "; ") + std::string("energy tolerance ") +
              std::to_string(tol_rel) + " x energy scale + " + std::to_string(spec.energy_tolerance) + " J";
  if (!first_intervention.empty()) row.note += (row.note.empty() ? "" : "; ") + first_intervention;
  if (guard.frozen()) row.note += (row.note.empty() ? "" : "; ") + std::string("guard froze the tissue");
  row.recovered = row.recovered && state_is_finite(state) && (!guard.frozen() || spec.expect_freeze);
  row.pass = row.recovered && row.energy_ratio <= 1.0 &&
             row.max_displacement <= row.displacement_bound;
  if (row.pass && spec.extra_check) row.pass = spec.extra_check(row);
  return row;
}

}  // namespace trocar::bench
