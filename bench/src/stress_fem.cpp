// The FEM part of the hard-case catalogue (see trocar/bench/stress.h): inverted tetrahedra for the
// linear and corotational reference FEM (4- and 10-node tets) and for the tet-based MSD (a
// parameterized BCC lattice), and a near-incompressible material (nu = 0.499) under load. Same pass criteria as the MSD cases:
// no NaN or Inf, energy never above energy in + tolerance, displacements bounded, valid final state.
#include <algorithm>
#include <cmath>
#include <memory>
#include <string>

#include "stress_runner.h"
#include "trocar/fem.h"
#include "trocar/mesh_builders.h"
#include "trocar/parameterize.h"
#include "trocar/stable_step.h"

namespace trocar::bench {
namespace {

// 10 kPa soft tissue with water density: the constants of the accuracy study's blocks.
Material soft(double nu, double young = 1e4) {
  Material m;
  m.young_modulus = young;
  m.poisson_ratio = nu;
  m.density = 1000.0;
  return m;
}

bool finite_all(const std::vector<Vec3>& v) {
  for (const Vec3& p : v)
    if (!is_finite(p)) return false;
  return true;
}

double kinetic(const FemModel& m, const FemState& s) {
  double e = 0.0;
  for (std::size_t i = 0; i < s.vel.size(); ++i)
    if (m.node_kind[i] == NodeKind::kFree) e += 0.5 * m.node_mass[i] * dot(s.vel[i], s.vel[i]);
  return e;
}

double max_disp(const FemModel& m, const std::vector<Vec3>& pos) {
  double d = 0.0;
  for (std::size_t i = 0; i < pos.size(); ++i) d = std::max(d, norm(pos[i] - m.node_rest_pos[i]));
  return d;
}

// A 3 x 1 x 1 cm box of 6 x 2 x 2 hexes (144 tets), x = 0 face pinned; `quadratic`: the same tets
// as 10-node elements (the mid-edge nodes of the pinned face are pinned with it).
FemModel fem_box(double nu, double young, double alpha, double beta, double lx = 0.03, int nx = 6,
                 bool quadratic = false) {
  const TetMesh mesh = build_box_tets(lx, 0.01, 0.01, nx, 2, 2);
  std::vector<std::int32_t> fixed;
  for (std::size_t i = 0; i < mesh.nodes.size(); ++i)
    if (mesh.nodes[i].x < 1e-12) fixed.push_back(static_cast<std::int32_t>(i));
  FemModel m = quadratic ? build_fem_model_quadratic(mesh.nodes, mesh.tets, soft(nu, young), fixed,
                                                     "stress-box-t10")
                               .value()
                         : build_fem_model(mesh.nodes, mesh.tets, soft(nu, young), fixed,
                                           "stress-box")
                               .value();
  m.rayleigh_alpha = alpha;
  m.rayleigh_beta = beta;
  return m;
}

const char* order_tag(bool quadratic) { return quadratic ? "-t10" : ""; }

// Pushes the free end face (x = lx) back through the last two layers of hexes: x -> lx - 1.5 h.
// Every tet of the last layer is then inverted; the elements of the layer before are crushed.
void push_end_face_through(const FemModel& m, std::vector<Vec3>& pos, double lx, double h) {
  for (std::size_t i = 0; i < pos.size(); ++i)
    if (m.node_rest_pos[i].x > lx - 1e-12) pos[i].x = lx - 1.5 * h;
}

// Inverted elements at run time, implicit Euler: the body must untangle without NaN, energy never
// above its initial (strain) energy, and end with no inverted tet.
void fem_inverted_dynamic(std::vector<StressRow>& out) {
  for (bool quadratic : {false, true})
  for (FemFormulation f : {FemFormulation::kLinear, FemFormulation::kCorotational}) {
    const double lx = 0.03, h = 0.005;
    const FemModel model = fem_box(0.3, 1e4, 5.0, 1e-3, lx, 6, quadratic);
    FemState st = make_fem_rest_state(model);
    push_end_face_through(model, st.pos, lx, h);
    const int inverted0 = fem_inverted_count(model, st.pos);
    FemStepSettings ss;
    ss.formulation = f;
    ss.dt = 1e-3;
    FemWorkspace ws;
    const FemLoads loads;  // no load, no gravity: no work in
    StressRow row;
    row.case_name = "fem-inverted";
    row.integrator = std::string("implicit-euler-") + fem_formulation_name(f) + order_tag(quadratic);
    const double e0 = fem_strain_energy(model, f, st.pos);
    const double d0 = max_disp(model, st.pos);
    row.displacement_bound = 1.5 * d0;
    const double tol_rel = 0.01;
    double worst = 0.0;
    row.steps = 0;
    for (long n = 0; n < 2000; ++n) {
      const StepReport r = fem_step(model, st, loads, ss, ws);
      row.steps = n + 1;
      if ((r.flags & kStepNonFinite) || !finite_all(st.pos) || !finite_all(st.vel)) {
        row.nan_seen = true;
        break;
      }
      const double e = kinetic(model, st) + fem_strain_energy(model, f, st.pos);
      worst = std::max(worst, e / (e0 * (1.0 + tol_rel) + 1e-12));
      row.max_displacement = std::max(row.max_displacement, max_disp(model, st.pos));
    }
    const int inverted1 = row.nan_seen ? -1 : fem_inverted_count(model, st.pos);
    row.energy_ratio = worst;
    row.recovered = !row.nan_seen && inverted0 > 0 && inverted1 == 0;
    row.pass = row.recovered && worst <= 1.0 && row.max_displacement <= row.displacement_bound;
    row.note = "end face pushed 1.5 h back through the body at t = 0: " + std::to_string(inverted0) +
               " of " + std::to_string(model.tet_count()) + " tets inverted, " +
               std::to_string(inverted1) + " at the end; E0 = " + std::to_string(e0 * 1e3) +
               " mJ, energy tolerance 1% of E0";
    out.push_back(row);
  }
}

// The same inverted start, resolved by the static solver under a light body load (0.1 g, so the
// residual tolerance has a scale): it must reach the same equilibrium as a solve from rest, with
// no inverted tet and no NaN.
void fem_inverted_static(std::vector<StressRow>& out) {
  for (bool quadratic : {false, true})
  for (FemFormulation f : {FemFormulation::kLinear, FemFormulation::kCorotational}) {
    const double lx = 0.03, h = 0.005;
    const FemModel model = fem_box(0.3, 1e4, 0.0, 0.0, lx, 6, quadratic);
    FemLoads loads;
    loads.body_acceleration = Vec3{0.0, 0.0, -0.981};
    FemStaticSettings s;
    s.formulation = f;
    s.max_iterations = 200;
    FemState ref = make_fem_rest_state(model);
    const FemStaticReport ref_rep = fem_solve_static(model, ref, loads, s);
    FemState st = make_fem_rest_state(model);
    push_end_face_through(model, st.pos, lx, h);
    const int inverted0 = fem_inverted_count(model, st.pos);
    const double d0 = max_disp(model, st.pos);
    const FemStaticReport rep = fem_solve_static(model, st, loads, s);
    StressRow row;
    row.case_name = "fem-inverted";
    row.integrator = std::string("static-") + fem_formulation_name(f) + order_tag(quadratic);
    row.displacement_bound = 1.5 * d0;
    row.steps = rep.iterations;
    row.nan_seen = !finite_all(st.pos);
    double diff = 1e9;
    if (!row.nan_seen) {
      diff = 0.0;
      for (std::size_t i = 0; i < st.pos.size(); ++i) diff = std::max(diff, norm(st.pos[i] - ref.pos[i]));
    }
    row.max_displacement = std::max(d0, row.nan_seen ? 1e9 : max_disp(model, st.pos));
    // energy ratio: strain energy at the solution over the work of the load on it (U <= W)
    const std::vector<Vec3> load = fem_load_vector(model, loads);
    double work = 0.0;
    for (std::size_t i = 0; i < st.pos.size(); ++i)
      if (model.node_kind[i] == NodeKind::kFree && !row.nan_seen)
        work += dot(load[i], st.pos[i] - model.node_rest_pos[i]);
    const double u = row.nan_seen ? 1e9 : fem_strain_energy(model, f, st.pos);
    row.energy_ratio = u / (work * (1.0 + 1e-6) + 1e-15);
    row.recovered = !row.nan_seen && inverted0 > 0 && rep.converged && rep.inverted_elements == 0 &&
                    diff < 1e-6;
    row.pass = row.recovered && row.energy_ratio <= 1.0 && row.max_displacement <= row.displacement_bound;
    row.note = std::to_string(inverted0) + " tets inverted at the start, " +
               std::to_string(rep.inverted_elements) + " at the solution; " +
               (rep.converged ? "converged" : "NOT converged") + " in " +
               std::to_string(rep.iterations) + " iterations (from rest: " +
               std::to_string(ref_rep.iterations) + "); distance to the solution from rest " +
               std::to_string(diff * 1e6) + " um; energy ratio = U / W of the 0.1 g load";
    out.push_back(row);
  }
}

void fem_inverted(std::vector<StressRow>& out) {
  fem_inverted_dynamic(out);
  fem_inverted_static(out);
}

// Euler-Bernoulli tip deflection of a cantilever of length L, square side a, under self-weight.
double beam_tip_deflection(const Material& m, double len, double side, double g) {
  const double q = m.density * g * side * side;  // N/m
  const double inertia = side * side * side * side / 12.0;
  return q * len * len * len * len / (8.0 * m.young_modulus * inertia);
}

// Tip deflection of the 4 x 1 x 1 cm cantilever under gravity by the static solver.
double static_tip_deflection(double nu, FemFormulation f, bool quadratic, FemStaticReport* rep,
                             bool* finite) {
  const FemModel model = fem_box(nu, 1e5, 0.0, 0.0, 0.04, 8, quadratic);
  FemState st = make_fem_rest_state(model);
  FemLoads loads;
  loads.body_acceleration = Vec3{0.0, 0.0, -9.81};
  FemStaticSettings s;
  s.formulation = f;
  s.max_iterations = 200;
  *rep = fem_solve_static(model, st, loads, s);
  *finite = finite_all(st.pos);
  double w = 0.0;
  for (std::size_t i = 0; i < st.pos.size(); ++i)
    if (model.node_rest_pos[i].x > 0.04 - 1e-12) w = std::max(w, model.node_rest_pos[i].z - st.pos[i].z);
  return w;
}

// nu = 0.499: a cantilever under its own weight, statically and by implicit Euler from rest.
// Constant-strain tets lock in the near-incompressible limit (the beam comes out too stiff); the
// case checks that nothing goes non-finite or gains energy, not the deflection.
void fem_nu0499(std::vector<StressRow>& out) {
  const double len = 0.04, side = 0.01, nu = 0.499;
  for (bool quadratic : {false, true})
  for (FemFormulation f : {FemFormulation::kLinear, FemFormulation::kCorotational}) {
    // static: U must not exceed the work of the load (linear elasticity: U = W / 2)
    {
      FemStaticReport rep, rep3;
      bool fin = false, fin3 = false;
      const double w = static_tip_deflection(nu, f, quadratic, &rep, &fin);
      const double w3 = static_tip_deflection(0.3, f, quadratic, &rep3, &fin3);
      const FemModel model = fem_box(nu, 1e5, 0.0, 0.0, len, 8, quadratic);
      FemState st = make_fem_rest_state(model);
      FemLoads loads;
      loads.body_acceleration = Vec3{0.0, 0.0, -9.81};
      FemStaticSettings s;
      s.formulation = f;
      s.max_iterations = 200;
      fem_solve_static(model, st, loads, s);
      const std::vector<Vec3> load = fem_load_vector(model, loads);
      double work = 0.0;
      for (std::size_t i = 0; i < st.pos.size(); ++i)
        if (model.node_kind[i] == NodeKind::kFree) work += dot(load[i], st.pos[i] - model.node_rest_pos[i]);
      const double u = fem_strain_energy(model, f, st.pos);
      const double w_eb = beam_tip_deflection(soft(nu, 1e5), len, side, 9.81);
      StressRow row;
      row.case_name = "fem-nu-0499";
      row.integrator = std::string("static-") + fem_formulation_name(f) + order_tag(quadratic);
      row.steps = rep.iterations;
      row.nan_seen = !fin || !finite_all(st.pos);
      row.max_displacement = row.nan_seen ? 1e9 : max_disp(model, st.pos);
      row.displacement_bound = 2.0 * w_eb;
      row.energy_ratio = u / (work * (1.0 + 1e-6) + 1e-15);
      row.recovered = !row.nan_seen && rep.converged;
      row.pass = row.recovered && row.energy_ratio <= 1.0 && row.max_displacement <= row.displacement_bound;
      row.note = "tip deflection " + std::to_string(w * 1e3) + " mm vs " + std::to_string(w3 * 1e3) +
                 " mm at nu = 0.3 and " + std::to_string(w_eb * 1e3) +
                 " mm Euler-Bernoulli: volumetric locking (expected; milder in 10-node tets), ratio " +
                 std::to_string(w / w_eb) + "; " + (rep.converged ? "converged" : "NOT converged") +
                 "; energy ratio = U / W";
      out.push_back(row);
    }
    // dynamic: released from rest under gravity; E_mech = T + U <= W_gravity(t) + 1% of the scale
    {
      const FemModel model = fem_box(nu, 1e5, 2.0, 1e-3, len, 8, quadratic);
      FemState st = make_fem_rest_state(model);
      FemLoads loads;
      loads.body_acceleration = Vec3{0.0, 0.0, -9.81};
      const std::vector<Vec3> load = fem_load_vector(model, loads);
      FemStepSettings ss;
      ss.formulation = f;
      ss.dt = 1e-3;
      FemWorkspace ws;
      StressRow row;
      row.case_name = "fem-nu-0499";
      row.integrator = std::string("implicit-euler-") + fem_formulation_name(f) + order_tag(quadratic);
      row.displacement_bound = 2.0 * beam_tip_deflection(soft(nu, 1e5), len, side, 9.81);
      double worst = 0.0, scale = 0.0;
      for (long n = 0; n < 1500; ++n) {
        const StepReport r = fem_step(model, st, loads, ss, ws);
        row.steps = n + 1;
        if ((r.flags & kStepNonFinite) || !finite_all(st.pos) || !finite_all(st.vel)) {
          row.nan_seen = true;
          break;
        }
        double work = 0.0;
        for (std::size_t i = 0; i < st.pos.size(); ++i)
          if (model.node_kind[i] == NodeKind::kFree) work += dot(load[i], st.pos[i] - model.node_rest_pos[i]);
        const double e = kinetic(model, st) + fem_strain_energy(model, f, st.pos);
        scale = std::max(scale, e + std::abs(work));
        worst = std::max(worst, e / (work + 0.01 * scale + 1e-12));
        row.max_displacement = std::max(row.max_displacement, max_disp(model, st.pos));
      }
      row.energy_ratio = worst;
      row.recovered = !row.nan_seen;
      row.pass = row.recovered && worst <= 1.0 && row.max_displacement <= row.displacement_bound;
      row.note = "released under gravity, 1.5 s at 1 ms; energy tolerance 1% x energy scale; "
                 "locking (expected) keeps the sag below the beam value";
      out.push_back(row);
    }
  }
}

// Inverted tets in the tet-based MSD: a BCC lattice parameterized bcc-uniform, end face pushed
// through the body at t = 0. Springs have no volume term, so an inverted region may stay inverted
// (a mirrored configuration can be an equilibrium); the criteria are finiteness, energy and bounds.
int bcc_inverted_count(const TissueModel& m, const std::vector<Vec3>& pos) {
  int n = 0;
  for (const Tetrahedron& t : m.tetrahedra) {
    const auto at = [&](int k) { return pos[static_cast<std::size_t>(t.v[k])]; };
    const double v = tet_signed_volume(at(0), at(1), at(2), at(3));
    if (v <= 0.0) ++n;
  }
  return n;
}

void msd_bcc_inverted(std::vector<StressRow>& out) {
  for (Integrator integ : {Integrator::kImplicitEuler, Integrator::kSymplecticEuler}) {
    BccLatticeDef def;
    def.nx = 7;
    def.ny = 3;
    def.nz = 3;
    def.spacing = 0.005;
    TissueModel model = build_bcc_lattice(def).value();
    Material mat = soft(0.25);
    mat.damping_ratio = 20.0;
    parameterize(model, mat, Scheme::kBccUniform).value();
    model.name = "bcc";
    const double lx = 6 * def.spacing;
    for (std::size_t i = 0; i < model.node_rest_pos.size(); ++i)
      if (model.node_rest_pos[i].x < 1e-12) model.node_kind[i] = NodeKind::kPinned;
    TissueState st = make_rest_state(model);
    for (std::size_t i = 0; i < st.pos.size(); ++i)
      if (model.node_rest_pos[i].x > lx - 1e-12) st.pos[i].x = lx - 1.5 * def.spacing;
    const int inverted0 = bcc_inverted_count(model, st.pos);
    double d0 = 0.0;
    for (std::size_t i = 0; i < st.pos.size(); ++i) d0 = std::max(d0, norm(st.pos[i] - model.node_rest_pos[i]));
    StressSpec s;
    s.case_name = "msd-bcc-inverted";
    s.inputs.gravity = {0, 0, 0};
    const double dt_limit =
        estimate_stable_step(model, st, s.inputs, Integrator::kSymplecticEuler).dt_max;
    s.model = std::move(model);
    s.state = st;
    s.settings.integrator = integ;
    s.settings.dt = integ == Integrator::kImplicitEuler ? 1e-3 : 0.5 * dt_limit;
    s.steps = integ == Integrator::kImplicitEuler ? 1000 : static_cast<long>(1.0 / s.settings.dt);
    s.guarded = integ != Integrator::kImplicitEuler;
    s.displacement_bound = 1.5 * d0;
    s.energy_tolerance = 1e-9;
    auto last_inverted = std::make_shared<int>(inverted0);
    s.drive = [last_inverted](long, const TissueModel& m, TissueState& state) {
      *last_inverted = bcc_inverted_count(m, state.pos);
    };
    const int ntet = static_cast<int>(s.model.tetrahedra.size());
    StressRow row = run_stress(std::move(s));
    if (inverted0 == 0) row.pass = false;  // nothing inverted: the case would test nothing
    row.note = "bcc-uniform 7x3x3 lattice, end face pushed 1.5 h through at t = 0: " +
               std::to_string(inverted0) + " of " + std::to_string(ntet) + " tets inverted, " +
               std::to_string(*last_inverted) + " before the last step; " +
               (integ == Integrator::kImplicitEuler ? std::string("dt 1 ms")
                                                    : "dt = 0.5 x Gershgorin limit " +
                                                          std::to_string(dt_limit * 1e6) + " us, guarded") +
               "; " + row.note;
    out.push_back(row);
  }
}

StressCaseRegistration r1{{"fem-inverted", "inverted tets at run time, linear and corotational FEM", &fem_inverted}};
StressCaseRegistration r2{{"fem-nu-0499", "near-incompressible FEM cantilever (nu = 0.499) under gravity", &fem_nu0499}};
StressCaseRegistration r3{{"msd-bcc-inverted", "inverted tets in a bcc-uniform MSD lattice", &msd_bcc_inverted}};

}  // namespace
}  // namespace trocar::bench
