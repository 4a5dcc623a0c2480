// Static equilibrium by Newton's method: K_t(x) dx = f(x) on the free nodes, with a backtracking
// line search on the force-residual norm. The tangent K_t is the exact spring Jacobian (geometric
// preload term included, not clamped) factorised with a sparse LDL^T, which handles the indefinite
// tangents of compressed preloaded springs; if a step fails to reduce the residual we retry with the
// compression-clamped (positive semi-definite) tangent, which is a safe descent direction.
//
// The line search accepts a step when the total potential energy decreases by the Armijo amount
// (the energy is the right merit far from equilibrium: a near-inextensible bending structure
// makes the full Newton step stretch springs at second order, which raises the force residual
// but still lowers the energy) or when the force residual drops (the right merit close to
// equilibrium, where energy differences drown in round-off).
#include "trocar/static_solve.h"

#include <cmath>
#include <vector>

#include <Eigen/SparseCholesky>

#include "system_assembly.h"
#include "trocar/diagnostics.h"

namespace trocar {

namespace {


double free_force_norm(const TissueModel& model, const std::vector<Vec3>& force) {
  double s = 0.0;
  for (std::size_t i = 0; i < force.size(); ++i)
    if (model.node_kind[i] == NodeKind::kFree) s += norm2(force[i]);
  return std::sqrt(s);
}

}  // namespace

StaticSolveReport solve_static(const TissueModel& model, TissueState& state,
                               const StepInputs& inputs, const StaticSolveSettings& settings) {
  StaticSolveReport rep;
  const std::int32_t n = model.node_count();
  const auto nu = static_cast<std::size_t>(n);
  std::vector<Vec3> zero_vel(nu), force(nu), trial_pos(nu);
  std::vector<std::uint8_t> fixed(nu);
  for (std::size_t i = 0; i < nu; ++i) fixed[i] = model.node_kind[i] != NodeKind::kFree;
  for (auto& v : state.vel) v = Vec3{};
  if (state.external_force.size() != nu) state.external_force.assign(nu, Vec3{});

  // load scale: gravity + external + preload magnitudes on free nodes
  double load2 = 0.0, preload2 = 0.0;
  for (std::size_t i = 0; i < nu; ++i)
    if (!fixed[i]) load2 += norm2(inputs.gravity * model.node_mass[i] + state.external_force[i]);
  for (double p : model.spring_preload) preload2 += p * p;
  for (const Attachment& at : inputs.attachments)
    if (at.node >= 0 && at.node < n)
      load2 += norm2((at.anchor - model.node_rest_pos[static_cast<std::size_t>(at.node)]) * at.stiffness);
  const double scale = std::sqrt(load2) > 0.0 ? std::sqrt(load2)
                       : (std::sqrt(preload2) > 0.0 ? std::sqrt(preload2) : 1.0);

  detail::BlockSystem sys;
  Eigen::SparseMatrix<double> A;
  std::vector<Eigen::Triplet<double>> triplets;
  Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> ldlt;
  bool analyzed = false;
  Eigen::VectorXd rhs(3 * n), dx(3 * n);

  // total potential: springs and attachments, minus the work of gravity and external forces
  auto potential = [&](const std::vector<Vec3>& pos) {
    double pi = 0.0;
    for (std::size_t e = 0; e < model.spring_nodes.size(); ++e) {
      const auto [a, b] = model.spring_nodes[e];
      const double st = norm(pos[static_cast<std::size_t>(b)] - pos[static_cast<std::size_t>(a)]) -
                        model.spring_rest_length[e];
      pi += model.spring_preload[e] * st + 0.5 * model.spring_stiffness[e] * st * st;
    }
    for (const Attachment& at : inputs.attachments)
      if (at.node >= 0 && at.node < n)
        pi += 0.5 * at.stiffness * norm2(at.anchor - pos[static_cast<std::size_t>(at.node)]);
    for (std::size_t i = 0; i < nu; ++i)
      if (!fixed[i])
        pi -= dot(inputs.gravity * model.node_mass[i] + state.external_force[i], pos[i]);
    return pi;
  };
  auto eval = [&](const std::vector<Vec3>& pos) {
    compute_forces(model, pos, zero_vel, state.external_force, inputs, force);
    return free_force_norm(model, force);
  };
  double r = eval(state.pos);
  for (int it = 0; it < settings.max_iterations; ++it) {
    rep.iterations = it;
    rep.residual_norm = r;
    rep.relative_residual = r / scale;
    if (!std::isfinite(r)) break;
    if (rep.relative_residual <= settings.relative_tolerance) {
      rep.converged = true;
      break;
    }
    bool improved = false;
    for (int attempt = 0; attempt < 2 && !improved; ++attempt) {
      const bool clamp = attempt == 1;
      detail::assemble_system(model, state.pos, inputs, 0.0, 0.0, 1.0, clamp, sys);
      detail::to_eigen(sys, fixed, A, triplets);
      if (!analyzed) {
        ldlt.analyzePattern(A);
        analyzed = true;
      }
      ldlt.factorize(A);
      if (ldlt.info() != Eigen::Success) continue;
      for (std::size_t i = 0; i < nu; ++i)
        for (int c = 0; c < 3; ++c)
          rhs[static_cast<Eigen::Index>(3 * i) + c] = fixed[i] ? 0.0 : force[i][c];
      dx = ldlt.solve(rhs);
      if (!dx.allFinite()) continue;
      // backtracking: energy (Armijo) or residual decrease
      double slope = 0.0;  // d(potential)/d(alpha) at alpha = 0, = -f . dx
      for (std::size_t i = 0; i < nu; ++i)
        if (!fixed[i])
          for (int c = 0; c < 3; ++c) slope -= force[i][c] * dx[static_cast<Eigen::Index>(3 * i) + c];
      const double pi0 = potential(state.pos);
      double alpha = 1.0;
      for (int ls = 0; ls < 30; ++ls, alpha *= 0.5) {
        for (std::size_t i = 0; i < nu; ++i) {
          trial_pos[i] = state.pos[i];
          if (!fixed[i])
            trial_pos[i] += Vec3{dx[static_cast<Eigen::Index>(3 * i)],
                                 dx[static_cast<Eigen::Index>(3 * i) + 1],
                                 dx[static_cast<Eigen::Index>(3 * i) + 2]} * alpha;
        }
        const double rt = eval(trial_pos);
        const bool energy_ok = slope < 0.0 && potential(trial_pos) <= pi0 + 1e-4 * alpha * slope;
        const bool residual_ok = rt < (1.0 - 1e-4 * alpha) * r;
        if (std::isfinite(rt) && (energy_ok || residual_ok)) {
          state.pos.swap(trial_pos);
          r = rt;
          improved = true;
          break;
        }
      }
      if (!improved) eval(state.pos);  // restore `force` at the current point for the retry
    }
    if (settings.verbose)
      log_format(LogLevel::kDebug, "solve_static: iteration %d relative residual %.3e", it, r / scale);
    if (!improved) {
      rep.iterations = it + 1;
      break;
    }
    rep.iterations = it + 1;
  }
  rep.residual_norm = r;
  rep.relative_residual = r / scale;
  rep.converged = rep.relative_residual <= settings.relative_tolerance;
  state.force = force;
  return rep;
}

}  // namespace trocar
