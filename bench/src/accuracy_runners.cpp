// Model runners of the accuracy study: reference FEM and the two MSD parameterizations.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <string>

#include "accuracy.h"
#include "trocar/mesh_builders.h"
#include "trocar/parameterize.h"
#include "trocar/static_solve.h"
#include "trocar/step.h"
#include "trocar/tissue_state.h"

namespace trocar::bench::accuracy {

using Clock = std::chrono::steady_clock;

namespace {

double ms_since(Clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
}

double median(std::vector<double> v) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

std::string fmt_g(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.3g", v);
  return b;
}

std::size_t stage_count(const Problem& p) { return p.stages.empty() ? 1 : p.stages.size(); }

void fill_common(const Problem& p, RunRecord* r) {
  r->case_name = p.case_name;
  r->level = p.level;
  r->spacing = p.spacing;
  r->nodes = static_cast<std::int64_t>(p.mesh.nodes.size());
  r->reference = p.reference;
  r->norm = norm_name(p.norm);
  r->quantity = p.quantity;
  r->reference_name = p.reference_name;
}

void finish_error(const Problem& p, RunRecord* r) {
  if (r->measured.size() != p.reference.size() || p.reference.empty()) {
    r->ok = false;
    r->error = NAN;
    if (r->note.empty()) r->note = "no measurement";
    return;
  }
  r->error = compute_error(p.norm, r->measured, p.reference);
  if (!std::isfinite(r->error)) r->ok = false;
}

}  // namespace

double compute_error(ErrorNorm n, const std::vector<double>& m, const std::vector<double>& r) {
  if (m.size() != r.size() || r.empty()) return NAN;
  if (n == ErrorNorm::kMaxRelative) {
    double e = 0.0;
    for (std::size_t i = 0; i < m.size(); ++i) e = std::max(e, std::abs(m[i] - r[i]) / std::abs(r[i]));
    return e;
  }
  double num = 0.0, den = 0.0;
  for (std::size_t i = 0; i < m.size(); ++i) {
    num += (m[i] - r[i]) * (m[i] - r[i]);
    den += r[i] * r[i];
  }
  return std::sqrt(num / den);
}

const char* norm_name(ErrorNorm n) {
  return n == ErrorNorm::kMaxRelative ? "max-relative" : "relative-L2";
}

RunRecord run_fem(const Problem& p, FemFormulation f, const RunOptions& o, FemElementOrder order) {
  RunRecord r;
  fill_common(p, &r);
  const bool quadratic = order == FemElementOrder::kQuadratic;
  if (quadratic) {
    r.model = f == FemFormulation::kLinear ? "fem-quadratic" : "fem-corotational-quadratic";
  } else {
    r.model = f == FemFormulation::kLinear ? "fem-linear" : "fem-corotational";
  }
  r.integrator = "implicit-euler";
  auto built = quadratic
                   ? build_fem_model_quadratic(p.mesh.nodes, p.mesh.tets, p.material, p.pinned,
                                               p.case_name, p.quadratic_options)
                   : build_fem_model(p.mesh.nodes, p.mesh.tets, p.material, p.pinned, p.case_name);
  if (!built) {
    r.ok = false;
    r.note = built.error().message();
    return r;
  }
  FemModel model = std::move(built.value());
  r.elements = model.tet_count();
  // T10: the problem's load, stages and observer rebuilt for the model's nodes
  std::vector<Vec3> load = p.load;
  std::vector<Stage> stages = p.stages;
  ObserveFn observe = p.observe;
  if (quadratic) {
    r.nodes = model.node_count();
    load =
        p.quadratic_load ? p.quadratic_load(model) : std::vector<Vec3>(model.node_rest_pos.size());
    if (p.quadratic_contact) p.quadratic_contact(model, &stages, &observe);
  }
  FemState s = make_fem_rest_state(model);
  s.external_force = load;
  FemStaticSettings ss;
  ss.formulation = f;
  ss.relative_tolerance = 1e-8;
  // Jacobi CG: on 3D meshes above ~1k nodes it is 5-20x faster than SimplicialLDLT (fill-in)
  ss.linear_solver = LinearSolver::kConjugateGradient;
  ss.cg_tolerance = 1e-11;
  ss.max_cg_iterations = 40000;
  const auto t0 = Clock::now();
  const std::size_t nstage = stages.empty() ? 1 : stages.size();
  for (std::size_t k = 0; k < nstage; ++k) {
    if (!stages.empty()) {
      for (const auto& [node, x] : stages[k]) {
        model.node_kind[node] = NodeKind::kKinematic;
        s.pos[node] = x;
      }
    }
    const FemStaticReport rep = fem_solve_static(model, s, {}, ss);
    if (!rep.converged) r.note = "static not converged (residual " + fmt_g(rep.relative_residual) + ")";
    observe(k, s.pos, s.force, &r.measured);
  }
  r.static_ms = ms_since(t0);
  // dynamic timing: the transient from rest under the same loads, dt = 1 ms
  FemState d = make_fem_rest_state(model);
  d.external_force = load;
  if (!stages.empty()) {
    for (const auto& [node, x] : stages.back()) d.pos[node] = x;
  }
  FemWorkspace ws;
  FemStepSettings st;
  st.formulation = f;
  st.dt = 1e-3;
  if (f == FemFormulation::kCorotational) {
    // the matrix changes every step: warm-started Jacobi CG to 1e-6 beats refactorising
    st.linear_solver = LinearSolver::kConjugateGradient;
    st.cg_tolerance = 1e-6;
    st.max_cg_iterations = 300;
  }
  (void)fem_step(model, d, {}, st, ws);  // warm-up: pattern, first factorisation
  std::vector<double> times;
  for (int k = 0; k < o.timing_steps; ++k) {
    const auto t1 = Clock::now();
    const StepReport rep = fem_step(model, d, {}, st, ws);
    times.push_back(ms_since(t1));
    if (rep.flags & kStepNonFinite) {
      r.note += " non-finite step";
      break;
    }
  }
  r.step_ms = median(times);
  r.steps_per_second = r.step_ms > 0 ? 1000.0 / r.step_ms : 0.0;
  if (f == FemFormulation::kCorotational) r.note += (r.note.empty() ? "" : "; ") + std::string("step: CG 1e-6");
  else r.note += (r.note.empty() ? "" : "; ") + std::string("step: LDLT factorised once");
  r.memory_bytes = static_cast<double>(fem_model_bytes(model) + 4 * s.pos.size() * sizeof(Vec3));
  finish_error(p, &r);
  return r;
}

namespace {

// Upper bound of the highest angular frequency (physics-references S11, trace form):
// omega^2 <= max_i 2 sum_j k_ij / m_i.
double omega_max(const TissueModel& m) {
  std::vector<double> ksum(m.node_rest_pos.size(), 0.0);
  for (std::size_t s = 0; s < m.spring_nodes.size(); ++s) {
    ksum[m.spring_nodes[s].a] += m.spring_stiffness[s];
    ksum[m.spring_nodes[s].b] += m.spring_stiffness[s];
  }
  double w2 = 0.0;
  for (std::size_t i = 0; i < ksum.size(); ++i) {
    if (m.node_kind[i] == NodeKind::kFree && m.node_mass[i] > 0) w2 = std::max(w2, 2.0 * ksum[i] / m.node_mass[i]);
  }
  return std::sqrt(w2);
}

std::size_t msd_bytes(const TissueModel& m) {
  const std::size_t n = m.node_rest_pos.size(), s = m.spring_nodes.size();
  return n * (sizeof(Vec3) + 2 * sizeof(double) + 1) + s * (sizeof(SpringEnds) + 4 * sizeof(double) + 1) +
         m.tetrahedra.size() * sizeof(Tetrahedron) + m.surface_triangles.size() * sizeof(Triangle) +
         4 * n * sizeof(Vec3);
}

}  // namespace

std::vector<RunRecord> run_msd(const Problem& p, bool thesis, const RunOptions& o) {
  RunRecord base;
  fill_common(p, &base);
  base.model = thesis ? "msd-thesis" : "msd-naive";
  auto built = build_tet_mesh(p.mesh.nodes, p.mesh.tets, p.case_name);
  if (!built) {
    base.ok = false;
    base.note = built.error().message();
    return {base};
  }
  TissueModel model = std::move(built.value());
  auto par = parameterize(model, p.material, thesis ? Scheme::kWangCh7 : Scheme::kNaive);
  if (!par) {
    base.ok = false;
    base.note = par.error().message();
    return {base};
  }
  for (std::int32_t i : p.pinned) model.node_kind[i] = NodeKind::kPinned;
  base.springs = model.spring_count();
  base.elements = static_cast<std::int64_t>(model.tetrahedra.size());
  base.memory_bytes = static_cast<double>(msd_bytes(model));

  TissueState s = make_rest_state(model);
  s.external_force = p.load;
  StepInputs in;
  in.gravity = Vec3{0, 0, 0};
  StaticSolveSettings ss;
  ss.max_iterations = 40;
  ss.relative_tolerance = 1e-8;
  ss.linear_solver = LinearSolver::kConjugateGradient;  // as for the FEM: fill-in makes LDLT slow
  std::vector<Vec3> force(model.node_rest_pos.size());
  const auto t0 = Clock::now();
  for (std::size_t k = 0; k < stage_count(p); ++k) {
    if (!p.stages.empty()) {
      for (const auto& [node, x] : p.stages[k]) {
        model.node_kind[node] = NodeKind::kKinematic;
        s.pos[node] = x;
      }
    }
    const StaticSolveReport rep = solve_static(model, s, in, ss);
    if (!rep.converged) base.note = "static not converged (residual " + fmt_g(rep.relative_residual) + ")";
    compute_forces(model, s.pos, s.vel, s.external_force, in, force);
    p.observe(k, s.pos, force, &base.measured);
  }
  base.static_ms = ms_since(t0);
  finish_error(p, &base);

  std::vector<RunRecord> out;
  for (Integrator integ : {Integrator::kImplicitEuler, Integrator::kSymplecticEuler}) {
    RunRecord r = base;
    r.integrator = integrator_name(integ);
    StepSettings st;
    st.integrator = integ;
    st.dt = 1e-3;
    if (integ == Integrator::kSymplecticEuler) {
      const double w = omega_max(model);
      const double dt_stable = w > 0 ? 2.0 / w : 1.0;
      st.substeps = std::max(1, static_cast<int>(std::ceil(1e-3 / (0.9 * dt_stable))));
      r.substeps = st.substeps;
      if (st.substeps > 20000) {
        r.note += " explicit needs " + std::to_string(st.substeps) + " substeps per ms: not timed";
        r.ok = false;
        out.push_back(r);
        continue;
      }
    }
    TissueState d = make_rest_state(model);
    d.external_force = p.load;
    if (!p.stages.empty()) {
      for (const auto& [node, x] : p.stages.back()) d.pos[node] = x;
    }
    StepWorkspace ws;
    (void)step(model, d, in, st, ws);  // warm-up
    std::vector<double> times;
    const int nsteps = integ == Integrator::kSymplecticEuler && st.substeps > 200 ? std::max(3, o.timing_steps / 10)
                                                                                  : o.timing_steps;
    for (int k = 0; k < nsteps; ++k) {
      const auto t1 = Clock::now();
      const StepReport rep = step(model, d, in, st, ws);
      times.push_back(ms_since(t1));
      if (rep.flags & kStepNonFinite) {
        r.note += " non-finite step";
        break;
      }
    }
    r.step_ms = median(times);
    r.steps_per_second = r.step_ms > 0 ? 1000.0 / r.step_ms : 0.0;
    out.push_back(r);
  }
  return out;
}

}  // namespace trocar::bench::accuracy
