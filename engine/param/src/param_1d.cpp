// 1D beam parameterization: Wang (2005) Ch. 4, 5 (uniform chains, closed forms) and Ch. 6
// (any spacing, constrained least squares), plus the naive baseline. See trocar/param_1d2d.h.
//
// Readings of the garbled source used here (checked by hand, see docs/thesis-validation.md):
//  - (6.4)/(6.5) "V_{m-1} + V_m" = the left plus the right segment of node m (one segment at an
//    end), so B_m = EI l_m / 2 with l_m the node's influence length (half its segments), and
//    (6.15) reads sum_i P U^3 = -48 B_m = -24 EI l_m. Uniform interior check: 2U^3 (P1 + 8 P2) =
//    2U^3 (4 - 16) EI/U^2 = -24 EI U.
//  - (6.32): sum_i k U^2 = 4 C_m = EA (V_{m-1} + V_m) = 2 EA l_m; uniform interior check with
//    k2 = 0: 2 k1 U^2 = 2 EA U -> k1 = EA/U = (5.29).
//  - (6.23) is rank n-1 (the text says (6.20)); the dense solver's pivoted QR drops the dependent
//    row, so nothing is removed by hand.
#include <chrono>
#include <cmath>
#include <sstream>

#include "param_common.h"
#include "trocar/constrained_lsq.h"
#include "trocar/param_1d2d.h"

namespace trocar {

namespace {

// Row weights of the Ch. 6 least squares (multiply the non-dimensional residual; the text's
// Psi weights are their squares). w_b = 100 on (6.20) reproduces the shared notes' T7 run.
constexpr double kWeight620 = 10.0;   // sqrt(100)
constexpr double kWeight634 = 1.0;
constexpr int kMaxDenseSprings1d = 3000;

struct Chain {
  std::vector<double> influence;  // l_m, m
  // per node: incident springs with e = +1 if the spring lies on the node's left
  struct Incident {
    std::int32_t spring;
    double e;
  };
  std::vector<std::vector<Incident>> incident;
};

Chain analyse_chain(const TissueModel& model) {
  const std::int32_t n = model.node_count();
  Chain c;
  c.influence.assign(static_cast<size_t>(n), 0.0);
  c.incident.resize(static_cast<size_t>(n));
  // influence length from the structural springs: half of each adjacent segment
  for (std::int32_t s = 0; s < model.spring_count(); ++s) {
    const auto& e = model.spring_nodes[static_cast<size_t>(s)];
    const double xa = model.node_rest_pos[static_cast<size_t>(e.a)].x;
    const double xb = model.node_rest_pos[static_cast<size_t>(e.b)].x;
    // a spring lies on the left of the end with the larger x
    c.incident[static_cast<size_t>(e.a)].push_back({s, xb < xa ? 1.0 : -1.0});
    c.incident[static_cast<size_t>(e.b)].push_back({s, xa < xb ? 1.0 : -1.0});
    if (model.spring_role[static_cast<size_t>(s)] == SpringRole::kStructural) {
      const double half = 0.5 * model.spring_rest_length[static_cast<size_t>(s)];
      c.influence[static_cast<size_t>(e.a)] += half;
      c.influence[static_cast<size_t>(e.b)] += half;
    }
  }
  return c;
}

// Spacing of a uniform chain, or 0 if the chain is not uniform (structural U, flexion 2U).
double uniform_spacing(const TissueModel& model) {
  double u = -1.0;
  for (std::int32_t s = 0; s < model.spring_count(); ++s)
    if (model.spring_role[static_cast<size_t>(s)] == SpringRole::kStructural) {
      u = model.spring_rest_length[static_cast<size_t>(s)];
      break;
    }
  if (u <= 0.0) return 0.0;
  for (std::int32_t s = 0; s < model.spring_count(); ++s) {
    const double l = model.spring_rest_length[static_cast<size_t>(s)];
    const SpringRole r = model.spring_role[static_cast<size_t>(s)];
    const double want = r == SpringRole::kFlexion ? 2.0 * u : u;
    if (r != SpringRole::kStructural && r != SpringRole::kFlexion) return 0.0;
    if (std::abs(l - want) > 1e-9 * want) return 0.0;
  }
  return u;
}

// Per-node Ch. 6 residuals (non-dimensional) for the model's current P and k.
void report_residuals_1d(const TissueModel& model, const Chain& c, const BeamSection& sec,
                         double e_mod, ParameterizationReport& rep) {
  const double ei = e_mod * sec.inertia, ea = e_mod * sec.area;
  const std::int32_t n = model.node_count();
  rep.node_residual.assign(static_cast<size_t>(n), 0.0);
  rep.max_residual = 0.0;
  for (std::int32_t m = 0; m < n; ++m) {
    const double l = c.influence[static_cast<size_t>(m)];
    double s15 = 0, s20 = 0, s32 = 0;
    for (const auto& in : c.incident[static_cast<size_t>(m)]) {
      const size_t s = static_cast<size_t>(in.spring);
      const double u = model.spring_rest_length[s];
      s15 += model.spring_preload[s] * u * u * u;
      s20 += model.spring_preload[s] * u;
      s32 += model.spring_stiffness[s] * u * u;
    }
    const double r15 = (s15 + 24.0 * ei * l) / (24.0 * ei * l);
    const double r20 = s20 / (24.0 * ei / l);
    const double r32 = (s32 - 2.0 * ea * l) / (2.0 * ea * l);
    const double r = std::max({std::abs(r15), std::abs(r20), std::abs(r32)});
    rep.node_residual[static_cast<size_t>(m)] = r;
    rep.max_residual = std::max(rep.max_residual, r);
  }
}

Result<int> solve_ch6_1d(TissueModel& model, const Chain& c, const BeamSection& sec,
                         double e_mod, const ParameterizationOptions& options) {
  const std::int32_t n = model.node_count();
  const std::int32_t ns = model.spring_count();
  if (ns > kMaxDenseSprings1d) {
    std::ostringstream os;
    os << "wang-ch6 on chains uses a dense solve; " << ns << " springs exceed the limit of "
       << kMaxDenseSprings1d;
    return make_error(model.name, os.str());
  }
  const double ei = e_mod * sec.inertia, ea = e_mod * sec.area;
  const double wa = std::sqrt(std::max(options.bend_weight, 0.0));
  const double wc = std::sqrt(std::max(options.stretch_weight, 0.0));
  int iterations = 0;
  // Phase 1: preloads. Soft (6.15), (6.20); hard (6.23).
  {
    ConstrainedLsqProblem pr;
    pr.A = Eigen::MatrixXd::Zero(2 * n, ns);
    pr.b = Eigen::VectorXd::Zero(2 * n);
    pr.weights = Eigen::VectorXd::Zero(2 * n);
    pr.C = Eigen::MatrixXd::Zero(n, ns);
    pr.d = Eigen::VectorXd::Zero(n);
    for (std::int32_t m = 0; m < n; ++m) {
      const double l = c.influence[static_cast<size_t>(m)];
      const double s15 = 24.0 * ei * l, s20 = 24.0 * ei / l, s23 = ei / (l * l);
      for (const auto& in : c.incident[static_cast<size_t>(m)]) {
        const double u = model.spring_rest_length[static_cast<size_t>(in.spring)];
        pr.A(2 * m, in.spring) += u * u * u / s15;
        pr.A(2 * m + 1, in.spring) += u / s20;
        pr.C(m, in.spring) += in.e / s23;
      }
      pr.b[2 * m] = -1.0;
      pr.weights[2 * m] = wa;
      pr.weights[2 * m + 1] = kWeight620;
    }
    const auto r = solve_constrained_lsq(pr);
    if (!r.ok) return make_error(model.name, "wang-ch6 preload phase: " + r.message);
    iterations += r.iterations;
    for (std::int32_t s = 0; s < ns; ++s) model.spring_preload[static_cast<size_t>(s)] = r.x[s];
  }
  // Phase 2: Hooke constants. Soft (6.32), (6.34); k >= 0.
  {
    ConstrainedLsqProblem pr;
    pr.A = Eigen::MatrixXd::Zero(2 * n, ns);
    pr.b = Eigen::VectorXd::Zero(2 * n);
    pr.weights = Eigen::VectorXd::Zero(2 * n);
    for (std::int32_t m = 0; m < n; ++m) {
      const double l = c.influence[static_cast<size_t>(m)];
      const double s32 = 2.0 * ea * l, s34 = 2.0 * ea;
      for (const auto& in : c.incident[static_cast<size_t>(m)]) {
        const double u = model.spring_rest_length[static_cast<size_t>(in.spring)];
        pr.A(2 * m, in.spring) += u * u / s32;
        pr.A(2 * m + 1, in.spring) += u * in.e / s34;
      }
      pr.b[2 * m] = 1.0;
      pr.weights[2 * m] = wc;
      pr.weights[2 * m + 1] = kWeight634;
    }
    for (int s = 0; s < ns; ++s) pr.nonnegative.push_back(s);
    const auto r = solve_constrained_lsq(pr);
    if (!r.ok) return make_error(model.name, "wang-ch6 Hooke phase: " + r.message);
    iterations += r.iterations;
    for (std::int32_t s = 0; s < ns; ++s)
      model.spring_stiffness[static_cast<size_t>(s)] = std::max(0.0, r.x[s]);
  }
  return iterations;
}

}  // namespace

Result<BeamSection> beam_section(const Material& material, const ParameterizationOptions& o) {
  BeamSection s;
  if (o.beam_area > 0.0 && o.beam_inertia > 0.0) {
    s.area = o.beam_area;
    s.inertia = o.beam_inertia;
    return s;
  }
  const double h = material.thickness;
  const double b = o.section_width > 0.0 ? o.section_width : h;
  if (h <= 0.0)
    return make_error(material.name, "1D beams need beam_area and beam_inertia, or a thickness");
  s.area = b * h;
  s.inertia = b * h * h * h / 12.0;
  return s;
}

IdealCharacteristic ideal_characteristic_1d(double ei, double u, double rho) {
  IdealCharacteristic c;
  if (std::abs(rho) < 1e-300) return c;
  c.du = 2.0 / rho * std::sin(u * rho / 2.0) - u;
  c.dv = 2.0 / rho * std::sin(u * rho) - 2.0 * u;
  const double half = std::sin(u * rho / 2.0);
  const double one_minus_cos = 2.0 * half * half;  // 1 - cos(U rho) without cancellation
  c.f1 = 2.0 * ei * rho * rho * std::cos(u * rho / 2.0) / one_minus_cos;
  c.f2 = -ei * rho * rho / one_minus_cos;
  return c;
}

Result<ParameterizationReport> parameterize_1d(TissueModel& model, const Material& material,
                                               Scheme scheme,
                                               const ParameterizationOptions& options) {
  const auto t0 = std::chrono::steady_clock::now();
  auto sec_r = beam_section(material, options);
  if (!sec_r) return sec_r.error();
  const BeamSection sec = *sec_r;
  const double e_mod = material.young_modulus;
  const double ei = e_mod * sec.inertia, ea = e_mod * sec.area;
  const Chain c = analyse_chain(model);
  ParameterizationReport rep;
  rep.scheme = scheme_name(scheme);
  const std::int32_t ns = model.spring_count();
  for (std::int32_t s = 0; s < ns; ++s) {
    model.spring_preload[static_cast<size_t>(s)] = 0.0;
    model.spring_stiffness[static_cast<size_t>(s)] = 0.0;
  }
  switch (scheme) {
    case Scheme::kNaive: {
      double sum_u2 = 0.0, length = 0.0;
      for (std::int32_t s = 0; s < ns; ++s) {
        const double u = model.spring_rest_length[static_cast<size_t>(s)];
        sum_u2 += u * u;
      }
      for (double l : c.influence) length += l;
      const double k = ea * length / sum_u2;
      for (std::int32_t s = 0; s < ns; ++s) model.spring_stiffness[static_cast<size_t>(s)] = k;
      break;
    }
    case Scheme::kWangCh4:
    case Scheme::kWangCh5: {
      const double u = uniform_spacing(model);
      if (u <= 0.0)
        return make_error(model.name, std::string(rep.scheme) +
                                          " needs a uniform chain with structural (U) and flexion "
                                          "(2U) springs; use wang-ch6 for other chains");
      const double p1 = 4.0 * ei / (u * u), p2 = -2.0 * ei / (u * u);
      const bool ch4 = scheme == Scheme::kWangCh4;
      const double k1 = ch4 ? 4.0 * ei / (u * u * u) : ea / u;
      const double k2 = ch4 ? ei / (2.0 * u * u * u) : 0.0;
      for (std::int32_t s = 0; s < ns; ++s) {
        const bool flex = model.spring_role[static_cast<size_t>(s)] == SpringRole::kFlexion;
        model.spring_preload[static_cast<size_t>(s)] = flex ? p2 : p1;
        model.spring_stiffness[static_cast<size_t>(s)] = flex ? k2 : k1;
      }
      if (ch4)
        rep.warnings.push_back(
            "wang-ch4 Hooke constants match pure bending only; axial stiffness is "
            "(k1 + 4 k2) U / EA = " +
            std::to_string((k1 + 4.0 * k2) * u / ea) + " of the beam's");
      break;
    }
    case Scheme::kWangCh6: {
      auto it = solve_ch6_1d(model, c, sec, e_mod, options);
      if (!it) return it.error();
      rep.iterations = *it;
      break;
    }
    default:
      return make_error(model.name, std::string("scheme ") + rep.scheme +
                                        " does not apply to a 1D chain (use naive, wang-ch4, "
                                        "wang-ch5 or wang-ch6)");
  }
  // masses: density * A * l_m; damping from the material
  for (std::int32_t m = 0; m < model.node_count(); ++m) {
    const double mass = material.density * sec.area * c.influence[static_cast<size_t>(m)];
    model.node_mass[static_cast<size_t>(m)] = mass;
    model.node_damping[static_cast<size_t>(m)] = material.damping_ratio * mass;
  }
  report_residuals_1d(model, c, sec, e_mod, rep);
  rep.rest_imbalance = detail::max_free_imbalance(model);
  rep.solve_seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return rep;
}

}  // namespace trocar
