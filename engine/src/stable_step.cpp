#include "trocar/stable_step.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "system_assembly.h"
#include "trocar/spring_jacobian.h"

namespace trocar {

namespace {

double inf_norm(const Mat3& m) {
  double best = 0.0;
  for (int r = 0; r < 3; ++r)
    best = std::max(best, std::abs(m(r, 0)) + std::abs(m(r, 1)) + std::abs(m(r, 2)));
  return best;
}

double gershgorin_omega2(const TissueModel& model, const TissueState& state,
                         const StepInputs& inputs) {
  const auto n = static_cast<std::size_t>(model.node_count());
  std::vector<double> row(n, 0.0);
  for (std::size_t e = 0; e < model.spring_nodes.size(); ++e) {
    const auto [a, b] = model.spring_nodes[e];
    const Mat3 j = spring_stiffness_block(state.pos[static_cast<std::size_t>(a)],
                                          state.pos[static_cast<std::size_t>(b)],
                                          model.spring_rest_length[e], model.spring_stiffness[e],
                                          model.spring_preload[e]);
    const double w = 2.0 * inf_norm(j);  // diagonal and off-diagonal contribution of the spring
    row[static_cast<std::size_t>(a)] += w;
    row[static_cast<std::size_t>(b)] += w;
  }
  for (const Attachment& at : inputs.attachments)
    if (at.node >= 0 && static_cast<std::size_t>(at.node) < n)
      row[static_cast<std::size_t>(at.node)] += at.stiffness;
  double w2 = 0.0;
  for (std::size_t i = 0; i < n; ++i)
    if (model.node_kind[i] == NodeKind::kFree && model.node_mass[i] > 0.0)
      w2 = std::max(w2, row[i] / model.node_mass[i]);
  return w2;
}

double power_iteration_omega2(const TissueModel& model, const TissueState& state,
                              const StepInputs& inputs, int* iterations) {
  const std::int32_t n = model.node_count();
  const auto nu = static_cast<std::size_t>(n);
  detail::BlockSystem k;
  detail::assemble_system(model, state.pos, inputs, 0.0, 0.0, 1.0, false, k);
  std::vector<double> v(3 * nu), w(3 * nu);
  // deterministic start vector with components in every direction
  for (std::size_t i = 0; i < 3 * nu; ++i) v[i] = std::sin(1.0 + 12.9898 * static_cast<double>(i));
  auto zero_fixed = [&](std::vector<double>& x) {
    for (std::size_t i = 0; i < nu; ++i)
      if (model.node_kind[i] != NodeKind::kFree) x[3 * i] = x[3 * i + 1] = x[3 * i + 2] = 0.0;
  };
  zero_fixed(v);
  double lambda = 0.0;
  int it = 0;
  for (; it < 200; ++it) {
    k.multiply(v.data(), w.data());
    zero_fixed(w);
    // Rayleigh quotient of the pencil (K, M)
    double vkv = 0.0, vmv = 0.0;
    for (std::size_t i = 0; i < nu; ++i)
      for (int c = 0; c < 3; ++c) {
        vkv += v[3 * i + static_cast<std::size_t>(c)] * w[3 * i + static_cast<std::size_t>(c)];
        vmv += model.node_mass[i] * v[3 * i + static_cast<std::size_t>(c)] * v[3 * i + static_cast<std::size_t>(c)];
      }
    const double next = vmv > 0.0 ? vkv / vmv : 0.0;
    // v <- M^-1 K v, normalised
    double nrm = 0.0;
    for (std::size_t i = 0; i < nu; ++i)
      for (int c = 0; c < 3; ++c) {
        const std::size_t q = 3 * i + static_cast<std::size_t>(c);
        v[q] = model.node_mass[i] > 0.0 ? w[q] / model.node_mass[i] : 0.0;
        nrm += v[q] * v[q];
      }
    nrm = std::sqrt(nrm);
    if (!(nrm > 0.0)) break;
    for (double& x : v) x /= nrm;
    if (it > 5 && std::abs(next - lambda) <= 1e-6 * std::abs(next)) {
      lambda = next;
      ++it;
      break;
    }
    lambda = next;
  }
  *iterations = it;
  return std::max(lambda, 0.0);
}

// Gershgorin bound of M^-1 C: node damping plus twice each spring's axial damping, plus
// attachment damping, per unit mass (1/s).
double gershgorin_damping(const TissueModel& model, const StepInputs& inputs) {
  const auto n = static_cast<std::size_t>(model.node_count());
  std::vector<double> row(n, 0.0);
  for (std::size_t i = 0; i < n; ++i) row[i] = model.node_damping[i];
  for (std::size_t e = 0; e < model.spring_nodes.size(); ++e) {
    row[static_cast<std::size_t>(model.spring_nodes[e].a)] += 2.0 * model.spring_damping[e];
    row[static_cast<std::size_t>(model.spring_nodes[e].b)] += 2.0 * model.spring_damping[e];
  }
  for (const Attachment& at : inputs.attachments)
    if (at.node >= 0 && static_cast<std::size_t>(at.node) < n)
      row[static_cast<std::size_t>(at.node)] += at.damping;
  double c = 0.0;
  for (std::size_t i = 0; i < n; ++i)
    if (model.node_kind[i] == NodeKind::kFree && model.node_mass[i] > 0.0)
      c = std::max(c, row[i] / model.node_mass[i]);
  return c;
}

}  // namespace

StableStepEstimate estimate_stable_step(const TissueModel& model, const TissueState& state,
                                        const StepInputs& inputs, Integrator integrator,
                                        StableStepMethod method) {
  StableStepEstimate est;
  const double w2 = method == StableStepMethod::kGershgorin
                        ? gershgorin_omega2(model, state, inputs)
                        : power_iteration_omega2(model, state, inputs, &est.iterations);
  est.omega_max = std::sqrt(w2);
  const double inf = std::numeric_limits<double>::infinity();
  switch (integrator) {
    case Integrator::kImplicitEuler:
    case Integrator::kProjective: est.dt_max = inf; break;
    case Integrator::kSymplecticEuler:
    case Integrator::kVelocityVerlet: {
      const double c = gershgorin_damping(model, inputs);
      est.damping_rate = c;
      if (w2 > 0.0)
        est.dt_max = (std::sqrt(c * c + 4.0 * w2) - c) / w2;
      else
        est.dt_max = c > 0.0 ? 2.0 / c : inf;
      break;
    }
    case Integrator::kForwardEulerWang: {
      // the least-damped free node sets the damping rate c = gamma / m (1/s)
      double c = inf;
      for (std::size_t i = 0; i < model.node_mass.size(); ++i)
        if (model.node_kind[i] == NodeKind::kFree && model.node_mass[i] > 0.0)
          c = std::min(c, model.node_damping[i] / model.node_mass[i]);
      if (!(c > 0.0) || !std::isfinite(c)) {
        est.dt_max = 0.0;  // undamped: unconditionally unstable
        break;
      }
      double dt = w2 > 0.0 ? c / w2 : inf;
      dt = std::min(dt, 2.0 / c);  // overdamped slow modes: the smaller root tends to 2/c
      if (w2 > 0.0 && c >= 2.0 * est.omega_max)
        dt = std::min(dt, (c - std::sqrt(c * c - 4.0 * w2)) / w2);
      est.dt_max = dt;
      break;
    }
  }
  return est;
}

}  // namespace trocar
