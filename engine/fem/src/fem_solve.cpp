// FEM solvers: assembly with a fixed sparsity pattern, static solve, implicit-Euler step.
#include <Eigen/IterativeLinearSolvers>
#include <Eigen/SparseCholesky>
#include <Eigen/SparseCore>
#include <algorithm>
#include <cmath>

#include "fem_internal.h"
#include "trocar/fem.h"

namespace trocar {

namespace {
bool dof_fixed(const FemModel& m, int d) {
  const int i = d / 3;
  if (m.node_kind[i] != NodeKind::kFree) return true;
  return i < static_cast<int>(m.node_fixed_axes.size()) && ((m.node_fixed_axes[i] >> (d % 3)) & 1u);
}
}  // namespace

using SpMat = Eigen::SparseMatrix<double>;

struct FemWorkspace::Impl {
  const FemModel* model = nullptr;   // pattern built for this model
  std::size_t tet_count = 0;
  int element_nodes = 0;                     // 4 or 10: the pattern's element order
  SpMat A;                                   // 3n x 3n, both triangles stored
  std::vector<int> offset;  // per tet, (3N)^2 entries: index into A.valuePtr() of entry (r, c)
  std::vector<Eigen::Matrix3d> rot;
  std::vector<Vec3> tmp, tmp2, load;
  Eigen::VectorXd rhs, sol;
  Eigen::SimplicialLDLT<SpMat> ldlt;
  bool pattern_analyzed = false;
  // cache of a factorised linear dynamic system
  bool linear_factor_valid = false;
  double linear_dt = 0.0;
  LinearSolver linear_solver = LinearSolver::kSparseCholesky;

  void prepare(const FemModel& m) {
    if (model == &m && tet_count == m.tets.size() && A.rows() == 3 * m.node_count() &&
        element_nodes == m.element_node_count()) {
      return;
    }
    model = &m;
    tet_count = m.tets.size();
    element_nodes = m.element_node_count();
    pattern_analyzed = false;
    linear_factor_valid = false;
    fem_detail::with_element_size(m, [&](auto nn) { build_pattern<decltype(nn)::value>(m); });
    const int n = 3 * m.node_count();
    tmp.assign(static_cast<std::size_t>(m.node_count()), Vec3{});
    tmp2 = tmp;
    load = tmp;
    rhs.setZero(n);
    sol.setZero(n);
  }

  template <int N>
  void build_pattern(const FemModel& m) {
    constexpr int D = 3 * N;
    const int n = 3 * m.node_count();
    std::vector<Eigen::Triplet<double>> trip;
    trip.reserve(m.tets.size() * D * D + static_cast<std::size_t>(n));
    for (int d = 0; d < n; ++d) trip.emplace_back(d, d, 0.0);
    for (std::size_t e = 0; e < m.tets.size(); ++e) {
      const std::int32_t* t = fem_detail::element_nodes(m, e);
      for (int i = 0; i < N; ++i)
        for (int j = 0; j < N; ++j)
          for (int a = 0; a < 3; ++a)
            for (int b = 0; b < 3; ++b) trip.emplace_back(3 * t[i] + a, 3 * t[j] + b, 0.0);
    }
    A.resize(n, n);
    A.setFromTriplets(trip.begin(), trip.end());
    A.makeCompressed();
    offset.assign(m.tets.size() * D * D, 0);
    const int* outer = A.outerIndexPtr();
    const int* inner = A.innerIndexPtr();
    for (std::size_t e = 0; e < m.tets.size(); ++e) {
      const std::int32_t* t = fem_detail::element_nodes(m, e);
      int* off = offset.data() + e * D * D;
      for (int j = 0; j < N; ++j)
        for (int b = 0; b < 3; ++b) {
          const int c = 3 * t[j] + b;
          for (int i = 0; i < N; ++i)
            for (int a = 0; a < 3; ++a) {
              const int r = 3 * t[i] + a;
              const int* lo = inner + outer[c];
              const int* hi = inner + outer[c + 1];
              const int* it = std::lower_bound(lo, hi, r);
              off[(3 * j + b) * D + (3 * i + a)] = static_cast<int>(it - inner);
            }
        }
    }
  }

  // A = cm * M + ck * sum R K R^T
  void assemble(const FemModel& m, double cm, double ck) {
    double* val = A.valuePtr();
    std::fill(val, val + A.nonZeros(), 0.0);
    fem_detail::with_element_size(m,
                                  [&](auto nn) { assemble_elements<decltype(nn)::value>(m, ck); });
    if (cm != 0.0) {
      for (int i = 0; i < m.node_count(); ++i)
        for (int a = 0; a < 3; ++a) A.coeffRef(3 * i + a, 3 * i + a) += cm * m.node_mass[i];
    }
  }

  template <int N>
  void assemble_elements(const FemModel& m, double ck) {
    constexpr int D = 3 * N;
    double* val = A.valuePtr();
    Eigen::Matrix<double, D, D> Ke;
    for (std::size_t e = 0; e < m.tets.size(); ++e) {
      const Eigen::Map<const Eigen::Matrix<double, D, D>> K(fem_detail::element_stiffness<N>(m, e));
      // block-wise R K_ij R^T: N^2 pairs of 3x3 products instead of two dense 3N x 3N products
      const Eigen::Matrix3d& R = rot[e];
      for (int j = 0; j < N; ++j)
        for (int i = 0; i < N; ++i)
          Ke.template block<3, 3>(3 * i, 3 * j).noalias() =
              ck * (R * K.template block<3, 3>(3 * i, 3 * j) * R.transpose());
      const int* off = offset.data() + e * D * D;
      for (int k = 0; k < D * D; ++k) val[off[k]] += Ke.data()[k];
    }
  }

  // Dirichlet rows/columns: x_d = xfix_d for fixed dofs; moves known columns into rhs.
  void apply_dirichlet(const FemModel& m, const std::vector<Vec3>* xfix) {
    const int n = static_cast<int>(A.cols());
    for (int c = 0; c < n; ++c) {
      const bool cfix = dof_fixed(m, c);
      for (SpMat::InnerIterator it(A, c); it; ++it) {
        const int r = static_cast<int>(it.row());
        const bool rfix = dof_fixed(m, r);
        if (!cfix && !rfix) continue;
        if (cfix && !rfix && xfix) rhs[r] -= it.value() * (*xfix)[c / 3][c % 3];
        it.valueRef() = (r == c) ? 1.0 : 0.0;
      }
    }
    for (int d = 0; d < n; ++d) {
      if (dof_fixed(m, d)) rhs[d] = xfix ? (*xfix)[d / 3][d % 3] : 0.0;
    }
  }

  // Solves A sol = rhs; returns false if the solver failed.
  bool solve(LinearSolver s, bool refactor, int max_cg, double cg_tol, int* iterations) {
    if (s == LinearSolver::kSparseCholesky) {
      if (refactor) {
        if (!pattern_analyzed) { ldlt.analyzePattern(A); pattern_analyzed = true; }
        ldlt.factorize(A);
      }
      if (ldlt.info() != Eigen::Success) return false;
      sol = ldlt.solve(rhs);
      if (iterations) *iterations = 1;
      return sol.allFinite();
    }
    Eigen::ConjugateGradient<SpMat, Eigen::Lower | Eigen::Upper> cg;
    cg.setMaxIterations(max_cg);
    cg.setTolerance(cg_tol);
    cg.compute(A);
    sol = cg.solveWithGuess(rhs, sol);
    if (iterations) *iterations = static_cast<int>(cg.iterations());
    return cg.info() == Eigen::Success && sol.allFinite();
  }
};

FemWorkspace::FemWorkspace() : impl_(std::make_unique<Impl>()) {}
FemWorkspace::~FemWorkspace() = default;
FemWorkspace::FemWorkspace(FemWorkspace&&) noexcept = default;
FemWorkspace& FemWorkspace::operator=(FemWorkspace&&) noexcept = default;

namespace {

double free_norm(const FemModel& m, const std::vector<Vec3>& f) {
  double s = 0.0;
  for (int d = 0; d < 3 * m.node_count(); ++d)
    if (!dof_fixed(m, d)) s += f[d / 3][d % 3] * f[d / 3][d % 3];
  return std::sqrt(s);
}
double fixed_norm(const FemModel& m, const std::vector<Vec3>& f) {
  double s = 0.0;
  for (int d = 0; d < 3 * m.node_count(); ++d)
    if (dof_fixed(m, d)) s += f[d / 3][d % 3] * f[d / 3][d % 3];
  return std::sqrt(s);
}

// rhs += sum_e R K X_e (the rest-shape term of f = -R K (R^T x - X))
template <int N>
void add_rest_term(const FemModel& model, const std::vector<Eigen::Matrix3d>& rot,
                   Eigen::VectorXd* rhs) {
  constexpr int D = 3 * N;
  for (std::size_t e = 0; e < model.tets.size(); ++e) {
    const std::int32_t* t = fem_detail::element_nodes(model, e);
    const Eigen::Map<const Eigen::Matrix<double, D, D>> K(
        fem_detail::element_stiffness<N>(model, e));
    Eigen::Matrix<double, D, 1> X;
    for (int i = 0; i < N; ++i) {
      const Vec3& p = model.node_rest_pos[t[i]];
      X.template segment<3>(3 * i) << p.x, p.y, p.z;
    }
    const Eigen::Matrix<double, D, 1> kx = K * X;
    for (int i = 0; i < N; ++i)
      rhs->template segment<3>(3 * t[i]) += rot[e] * kx.template segment<3>(3 * i);
  }
}

// out += R K R^T v per element (the warped stiffness times the velocity field)
template <int N>
void add_warped_kv(const FemModel& model, const std::vector<Eigen::Matrix3d>& rot,
                   const std::vector<Vec3>& vel, std::vector<Vec3>* out) {
  constexpr int D = 3 * N;
  for (std::size_t e = 0; e < model.tets.size(); ++e) {
    const std::int32_t* t = fem_detail::element_nodes(model, e);
    const Eigen::Map<const Eigen::Matrix<double, D, D>> K(
        fem_detail::element_stiffness<N>(model, e));
    Eigen::Matrix<double, D, 1> v;
    for (int i = 0; i < N; ++i) {
      const Vec3& vi = vel[t[i]];
      v.template segment<3>(3 * i) = rot[e].transpose() * Eigen::Vector3d(vi.x, vi.y, vi.z);
    }
    const Eigen::Matrix<double, D, 1> kv = K * v;
    for (int i = 0; i < N; ++i) {
      const Eigen::Vector3d r = rot[e] * kv.template segment<3>(3 * i);
      (*out)[t[i]] += Vec3(r.x(), r.y(), r.z());
    }
  }
}

}  // namespace

FemStaticReport fem_solve_static(const FemModel& model, FemState& state, const FemLoads& loads,
                                 const FemStaticSettings& settings) {
  FemStaticReport rep;
  FemWorkspace ws;
  FemWorkspace::Impl& w = ws.impl();
  w.prepare(model);
  const int nn = model.node_count();
  w.load = fem_load_vector(model, loads);
  for (int i = 0; i < nn; ++i) {
    w.load[i] += state.external_force[i];
    if (model.node_kind[i] == NodeKind::kPinned) state.pos[i] = model.node_rest_pos[i];
    state.vel[i] = Vec3{};
  }
  const double load_norm = free_norm(model, w.load);
  const int max_it = settings.formulation == FemFormulation::kLinear ? 1 : settings.max_iterations;
  double scale = load_norm;
  double previous = 1e300;
  for (int it = 0; it < max_it; ++it) {
    fem_detail::element_rotations(model, settings.formulation, state.pos, &w.rot);
    w.assemble(model, 0.0, 1.0);
    // rhs = f_ext + sum R K X_e
    for (int i = 0; i < nn; ++i)
      for (int a = 0; a < 3; ++a) w.rhs[3 * i + a] = w.load[i][a];
    fem_detail::with_element_size(
        model, [&](auto n) { add_rest_term<decltype(n)::value>(model, w.rot, &w.rhs); });
    w.apply_dirichlet(model, &state.pos);
    for (int i = 0; i < nn; ++i) w.sol.segment<3>(3 * i) << state.pos[i].x, state.pos[i].y, state.pos[i].z;
    int cg_it = 0;
    const bool ok = w.solve(settings.linear_solver, true, settings.max_cg_iterations,
                            settings.cg_tolerance, &cg_it);
    rep.iterations = it + 1;
    if (!ok) break;
    for (int d = 0; d < 3 * nn; ++d) {
      if (!dof_fixed(model, d)) state.pos[d / 3][d % 3] = w.sol[d];
    }
    // residual at the new positions
    fem_elastic_forces(model, settings.formulation, state.pos, state.force);
    for (int i = 0; i < nn; ++i) state.force[i] += w.load[i];
    scale = std::max({load_norm, fixed_norm(model, state.force), 1e-300});
    rep.relative_residual = free_norm(model, state.force) / scale;
    if (!std::isfinite(rep.relative_residual)) break;
    if (rep.relative_residual <= settings.relative_tolerance ||
        settings.formulation == FemFormulation::kLinear) {
      rep.converged = rep.relative_residual <= std::max(settings.relative_tolerance, 1e-6);
      break;
    }
    // Stagnation at the round-off floor: accept once the residual is small and stops falling.
    // A large residual that stalls or grows is not a floor: from a tangled start (inverted
    // elements) the fixed-point iteration often climbs for a few iterations while the rotations
    // settle, so it goes on until max_iterations (stress case fem-inverted, 10-node rows).
    if (it > 0 && rep.relative_residual > 0.5 * previous && rep.relative_residual <= 1e-6) {
      rep.converged = true;
      break;
    }
    previous = rep.relative_residual;
  }
  rep.inverted_elements = fem_inverted_count(model, state.pos);
  return rep;
}

StepReport fem_step(const FemModel& model, FemState& state, const FemLoads& loads,
                    const FemStepSettings& settings, FemWorkspace& workspace) {
  StepReport rep;
  if (!(settings.dt > 0.0) || !std::isfinite(settings.dt)) {
    rep.flags |= kStepBadInput;
    return rep;
  }
  FemWorkspace::Impl& w = workspace.impl();
  w.prepare(model);
  const int nn = model.node_count();
  const double dt = settings.dt, al = model.rayleigh_alpha, be = model.rayleigh_beta;
  const bool linear = settings.formulation == FemFormulation::kLinear;

  fem_detail::element_rotations(model, settings.formulation, state.pos, &w.rot);
  // f = f_el(x) + f_ext
  for (Vec3& f : state.force) f = Vec3{};
  fem_detail::accumulate_forces(model, w.rot, state.pos, state.force);
  w.load = fem_load_vector(model, loads);
  for (int i = 0; i < nn; ++i) state.force[i] += w.load[i] + state.external_force[i];
  // K v (warped), into tmp: K v = -(forces of displacement field v about zero rest) computed as
  // R K R^T v per element.
  for (Vec3& t : w.tmp) t = Vec3{};
  fem_detail::with_element_size(
      model, [&](auto n) { add_warped_kv<decltype(n)::value>(model, w.rot, state.vel, &w.tmp); });
  // rhs = dt (f - alpha M v - beta K v - dt K v)
  for (int i = 0; i < nn; ++i) {
    const Vec3 r = (state.force[i] - state.vel[i] * (al * model.node_mass[i]) - w.tmp[i] * (be + dt)) * dt;
    w.rhs.segment<3>(3 * i) << r.x, r.y, r.z;
  }
  const bool refactor = !linear || !w.linear_factor_valid || w.linear_dt != dt ||
                        w.linear_solver != settings.linear_solver;
  if (refactor || settings.linear_solver == LinearSolver::kConjugateGradient) {
    // CG needs the matrix every call; for the linear formulation it is unchanged but cheap to keep.
    if (refactor) {
      w.assemble(model, 1.0 + dt * al, dt * be + dt * dt);
    }
  }
  // Dirichlet: dv = 0 on pinned and kinematic nodes (their motion is prescribed by the host).
  if (refactor) {
    w.apply_dirichlet(model, nullptr);
  } else {
    for (int d = 0; d < 3 * nn; ++d)
      if (dof_fixed(model, d)) w.rhs[d] = 0.0;
  }
  w.sol.setZero();
  int iters = 0;
  const bool ok = w.solve(settings.linear_solver, refactor, settings.max_cg_iterations,
                          settings.cg_tolerance, &iters);
  rep.linear_iterations = iters;
  if (linear && refactor && ok) {
    w.linear_factor_valid = true;
    w.linear_dt = dt;
    w.linear_solver = settings.linear_solver;
  }
  if (!ok) rep.flags |= kStepLinearNotConverged;
  for (int i = 0; i < nn; ++i) {
    if (model.node_kind[i] == NodeKind::kPinned) {
      state.vel[i] = Vec3{};
      continue;
    }
    if (model.node_kind[i] == NodeKind::kFree && ok) {
      // held axes get dv = 0 from the solve, so a roller keeps the velocity the host gave it
      state.vel[i] += Vec3(w.sol[3 * i], w.sol[3 * i + 1], w.sol[3 * i + 2]);
    }
    state.pos[i] += state.vel[i] * dt;
  }
  state.time += dt;
  ++state.step_count;
  for (int i = 0; i < nn; ++i) {
    if (!is_finite(state.pos[i]) || !is_finite(state.vel[i])) {
      rep.flags |= kStepNonFinite;
      break;
    }
  }
  return rep;
}

}  // namespace trocar
