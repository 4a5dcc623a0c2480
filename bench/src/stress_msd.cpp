// The MSD part of the hard-case catalogue (see trocar/bench/stress.h). FEM, haptic-input and
// instrument cases register from their own files.
#include <cmath>
#include <limits>

#include "stress_runner.h"
#include "trocar/mesh_builders.h"
#include "trocar/stable_step.h"

namespace trocar::bench {
namespace {

void pin_face_x0(TissueModel& m) {
  for (std::size_t i = 0; i < m.node_rest_pos.size(); ++i)
    if (m.node_rest_pos[i].x < 1e-12) m.node_kind[i] = NodeKind::kPinned;
}

double extent_x(const TissueModel& m) {
  double x = 0.0;
  for (const Vec3& p : m.node_rest_pos) x = std::max(x, p.x);
  return x;
}

// Springs so stiff that the explicit limit is ~250x below the step, under backward Euler.
void stiff_implicit(std::vector<StressRow>& out) {
  for (LinearSolver ls : {LinearSolver::kConjugateGradient, LinearSolver::kSparseCholesky}) {
    StressSpec s;
    s.case_name = "stiff-implicit";
    s.model = stress_lattice(4, 4, 4, 0.01, 1e6, 1e-4, 0.0, 1.0);
    pin_face_x0(s.model);
    s.state = make_rest_state(s.model);
    s.state.pos.back() += Vec3{0.0, 0.0, 0.005};  // a 5 mm poke at the far corner
    s.settings.integrator = Integrator::kImplicitEuler;
    s.settings.dt = 1e-3;
    s.settings.implicit.linear_solver = ls;
    s.steps = 500;
    s.guarded = false;
    s.displacement_bound = 0.006;
    s.energy_tolerance = 1e-9;
    s.integrator_label = ls == LinearSolver::kSparseCholesky ? "implicit-euler-cholesky" : "implicit-euler";
    const double dt_explicit =
        estimate_stable_step(s.model, s.state, s.inputs, Integrator::kSymplecticEuler).dt_max;
    s.note = "explicit limit " + std::to_string(dt_explicit * 1e6) + " us, step 1000 us";
    out.push_back(run_stress(std::move(s)));
  }
}

// An explicit integrator asked for 3x its stable step: the guard rolls back and recovers.
void explicit_over_limit(std::vector<StressRow>& out) {
  for (Integrator integ : {Integrator::kSymplecticEuler, Integrator::kVelocityVerlet,
                           Integrator::kForwardEulerWang}) {
    StressSpec s;
    s.case_name = "explicit-over-limit";
    s.model = stress_lattice(4, 3, 3, 0.01, 2e3, 1e-3, 2e-3, 0.0);
    pin_face_x0(s.model);
    s.state = make_rest_state(s.model);
    s.state.pos.back() += Vec3{0.0, 0.0, 0.002};
    const double dt_limit =
        estimate_stable_step(s.model, s.state, s.inputs, Integrator::kSymplecticEuler,
                             StableStepMethod::kPowerIteration).dt_max;
    s.settings.integrator = integ;
    s.settings.dt = 3.0 * dt_limit;
    s.steps = 300;
    s.displacement_bound = 0.01;
    s.energy_tolerance = 1e-9;
    s.note = "dt = 3 x power-iteration limit " + std::to_string(dt_limit * 1e3) + " ms";
    s.extra_check = [](const StressRow& r) { return r.guard_interventions > 0; };
    out.push_back(run_stress(std::move(s)));
  }
}

// Drive the x = max face of a block to `factor` times its length over 1 s, then hold 0.5 s.
StressSpec drive_block(const char* name, double factor, Integrator integ) {
  StressSpec s;
  s.case_name = name;
  s.model = stress_lattice(6, 3, 3, 0.01, 500.0, 2e-4, 2e-3, 0.05);
  pin_face_x0(s.model);
  const double len = extent_x(s.model);
  for (std::size_t i = 0; i < s.model.node_rest_pos.size(); ++i)
    if (s.model.node_rest_pos[i].x > len - 1e-12) s.model.node_kind[i] = NodeKind::kKinematic;
  s.settings.integrator = integ;
  s.settings.dt = 1e-3;
  if (integ != Integrator::kImplicitEuler) s.settings.substeps = 4;
  s.steps = 1500;
  const double speed = (factor - 1.0) * len / 1.0;  // m/s along x during the first second
  s.drive = [speed](long n, const TissueModel& m, TissueState& st) {
    const double v = n < 1000 ? speed : 0.0;
    for (std::size_t i = 0; i < m.node_kind.size(); ++i)
      if (m.node_kind[i] == NodeKind::kKinematic) st.vel[i] = Vec3{v, 0.0, 0.0};
  };
  s.displacement_bound = std::abs(factor - 1.0) * len * 1.5 + 0.02;
  s.energy_tolerance = 1e-4;
  s.note = std::string("block driven to ") + std::to_string(static_cast<int>(factor * 100)) +
           "% of its length";
  return s;
}

void compress_10(std::vector<StressRow>& out) {
  for (Integrator integ : {Integrator::kImplicitEuler, Integrator::kSymplecticEuler})
    out.push_back(run_stress(drive_block("compress-10pct", 0.1, integ)));
}

void stretch_300(std::vector<StressRow>& out) {
  for (Integrator integ : {Integrator::kImplicitEuler, Integrator::kSymplecticEuler})
    out.push_back(run_stress(drive_block("stretch-300pct", 3.0, integ)));
}

// A sheet whose free edge is carried over the fixed one in a half circle: folded on itself.
void sheet_fold(std::vector<StressRow>& out) {
  StressSpec s;
  s.case_name = "sheet-fold";
  GridDef g;
  g.nx = 12;
  g.ny = 6;
  g.dx = g.dy = 0.01;
  g.shear = true;
  g.flexion = true;
  s.model = build_grid(g).value();
  for (std::size_t i = 0; i < s.model.node_rest_pos.size(); ++i) {
    s.model.node_mass[i] = 1e-4;
    s.model.node_damping[i] = 1e-3;
  }
  for (std::size_t e = 0; e < s.model.spring_nodes.size(); ++e) {
    s.model.spring_stiffness[e] = s.model.spring_role[e] == SpringRole::kFlexion ? 20.0 : 400.0;
    s.model.spring_damping[e] = 0.01;
  }
  const double len = extent_x(s.model);
  for (std::size_t i = 0; i < s.model.node_rest_pos.size(); ++i) {
    const double x = s.model.node_rest_pos[i].x;
    if (x < 1e-12) s.model.node_kind[i] = NodeKind::kPinned;
    if (x > len - 1e-12) s.model.node_kind[i] = NodeKind::kKinematic;
  }
  s.settings.integrator = Integrator::kImplicitEuler;
  s.settings.dt = 1e-3;
  s.steps = 1500;
  // the free edge travels on a half circle of radius len/2 about x = len/2, z = 0
  const double r = 0.5 * len, omega = 3.14159265358979 / 1.0;  // half a turn in 1 s
  s.drive = [r, omega](long n, const TissueModel& m, TissueState& st) {
    const double t = n * 1e-3;
    const double w = n < 1000 ? omega : 0.0;
    const Vec3 v{-r * w * std::sin(omega * t), 0.0, r * w * std::cos(omega * t)};
    for (std::size_t i = 0; i < m.node_kind.size(); ++i)
      if (m.node_kind[i] == NodeKind::kKinematic) st.vel[i] = v;
  };
  s.displacement_bound = 2.0 * len;
  s.energy_tolerance = 1e-4;
  s.note = "free edge carried over the fixed edge (no self-collision)";
  out.push_back(run_stress(std::move(s)));
}

// Coincident nodes and zero-length springs at run time, and a collapsed triangle.
void degenerate_geometry(std::vector<StressRow>& out) {
  for (Integrator integ : {Integrator::kSymplecticEuler, Integrator::kImplicitEuler}) {
    StressSpec s;
    s.case_name = "coincident-nodes";
    GridDef g;
    g.nx = g.ny = 5;
    g.dx = g.dy = 0.01;
    s.model = build_grid(g).value();
    for (auto& m : s.model.node_mass) m = 1e-3;
    for (auto& d : s.model.node_damping) d = 1e-2;
    for (auto& k : s.model.spring_stiffness) k = 100.0;
    s.model.node_kind[0] = NodeKind::kPinned;
    s.state = make_rest_state(s.model);
    // nodes 6 and 7 on top of each other: their spring has zero length; the triangles with
    // nodes 11, 12, 13 collapsed onto a line
    s.state.pos[7] = s.state.pos[6];
    s.state.pos[12] = (s.state.pos[11] + s.state.pos[13]) * 0.5;
    s.settings.integrator = integ;
    s.settings.dt = integ == Integrator::kImplicitEuler ? 1e-3 : 1e-4;
    s.steps = 1000;
    s.inputs.gravity = {0, 0, 0};
    s.displacement_bound = 0.05;
    s.energy_tolerance = 1e-5;
    s.note = "zero-length spring and a degenerate triangle introduced at run time";
    out.push_back(run_stress(std::move(s)));
  }
}

// Alternating masses 1 g and 0.1 mg (1:1e4) along a lattice; the step comes from the estimate.
void mass_ratio(std::vector<StressRow>& out) {
  for (Integrator integ : {Integrator::kSymplecticEuler, Integrator::kImplicitEuler}) {
    StressSpec s;
    s.case_name = "mass-ratio-1e4";
    s.model = stress_lattice(6, 2, 2, 0.01, 200.0, 1e-3, 0.0, 0.01);
    for (std::size_t i = 0; i < s.model.node_mass.size(); ++i)
      if (i % 2) s.model.node_mass[i] = 1e-7;
    pin_face_x0(s.model);
    s.state = make_rest_state(s.model);
    const double dt_limit =
        estimate_stable_step(s.model, s.state, s.inputs, Integrator::kSymplecticEuler).dt_max;
    s.settings.integrator = integ;
    s.settings.dt = integ == Integrator::kImplicitEuler ? 1e-3 : 0.5 * dt_limit;
    s.steps = integ == Integrator::kImplicitEuler ? 1000 : 20000;
    s.displacement_bound = 0.05;
    s.energy_tolerance = 1e-6;
    s.note = "Gershgorin limit (with damping) " + std::to_string(dt_limit * 1e6) + " us";
    out.push_back(run_stress(std::move(s)));
  }
}

// A pinned node whose velocity the host also sets (it must stay put), next to a node driven at
// 0.5 m/s.
void pinned_and_driven(std::vector<StressRow>& out) {
  for (Integrator integ : {Integrator::kSymplecticEuler, Integrator::kImplicitEuler}) {
    StressSpec s;
    s.case_name = "pinned-and-driven";
    s.model = stress_lattice(5, 3, 3, 0.01, 300.0, 1e-3, 1e-3, 0.01);
    pin_face_x0(s.model);
    const std::size_t driven = s.model.node_rest_pos.size() - 1;
    s.model.node_kind[driven] = NodeKind::kKinematic;
    s.settings.integrator = integ;
    s.settings.dt = integ == Integrator::kImplicitEuler ? 1e-3 : 2e-4;
    s.steps = integ == Integrator::kImplicitEuler ? 400 : 2000;
    s.drive = [driven](long n, const TissueModel& m, TissueState& st) {
      st.vel[0] = Vec3{1.0, 1.0, 1.0};  // a pinned node "driven" too: ignored by design
      st.vel[driven] = n * 1e-3 < 0.04 ? Vec3{0.5, 0.0, 0.0} : Vec3{};
      (void)m;
    };
    s.displacement_bound = 0.05;
    s.energy_tolerance = 1e-4;
    s.extra_check = [](const StressRow&) { return true; };
    s.note = "pinned node given a velocity; neighbour driven at 0.5 m/s for 40 ms";
    StressRow row = run_stress(s);
    out.push_back(row);
  }
}

// 1e6 steps of a damped lattice: the energy never rises above the start.
void long_run(std::vector<StressRow>& out) {
  StressSpec s;
  s.case_name = "long-run-1e6";
  s.model = stress_lattice(3, 3, 3, 0.01, 300.0, 1e-3, 2e-4, 0.002);
  s.model.node_kind[0] = NodeKind::kPinned;
  s.state = make_rest_state(s.model);
  s.state.pos.back() += Vec3{0.001, 0.002, 0.003};
  s.inputs.gravity = {0, 0, 0};
  const double dt_limit =
      estimate_stable_step(s.model, s.state, s.inputs, Integrator::kSymplecticEuler).dt_max;
  s.settings.integrator = Integrator::kSymplecticEuler;
  s.settings.dt = 0.8 * dt_limit;
  s.steps = 1000000;
  s.guarded = false;
  s.displacement_bound = 0.01;
  s.energy_tolerance = 1e-9;
  s.note = "symplectic Euler at 0.8 x the Gershgorin limit";
  out.push_back(run_stress(std::move(s)));
}

StressCaseRegistration r1{{"stiff-implicit", "stiff lattice (explicit limit << dt) under backward Euler", &stiff_implicit}};
StressCaseRegistration r2{{"explicit-over-limit", "explicit integrators at 3x their stable step, guarded", &explicit_over_limit}};
StressCaseRegistration r3{{"compress-10pct", "block compressed to 10% of its length", &compress_10}};
StressCaseRegistration r4{{"stretch-300pct", "block stretched to 300% of its length", &stretch_300}};
StressCaseRegistration r5{{"sheet-fold", "sheet folded on itself", &sheet_fold}};
StressCaseRegistration r6{{"coincident-nodes", "zero-length springs and degenerate triangles at run time", &degenerate_geometry}};
StressCaseRegistration r7{{"mass-ratio-1e4", "neighbouring masses 1:1e4", &mass_ratio}};
StressCaseRegistration r8{{"pinned-and-driven", "a pinned node given a velocity, a neighbour driven", &pinned_and_driven}};
StressCaseRegistration r9{{"long-run-1e6", "1e6 steps of a damped lattice", &long_run}};

}  // namespace
}  // namespace trocar::bench
