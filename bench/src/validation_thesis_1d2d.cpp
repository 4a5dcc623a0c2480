// Validation cases of the 1D and 2D parameterization (Wang 2005 Ch. 4-6, Appendices A and E):
// appendix-a-central-load, chain-uniform, lattice-equilateral, appendix-e-fourier,
// strip-cantilever. Each row states the quantity and its reference; tolerances are justified in
// the comments and in docs/thesis-validation.md.
#include <cmath>
#include <random>
#include <sstream>
#include <string>

#include "trocar/bench/thesis1d2d.h"
#include "trocar/bench/validation.h"
#include "trocar/mesh_builders.h"
#include "trocar/param_1d2d.h"
#include "trocar/parameterize.h"
#include "trocar/static_solve.h"
#include "trocar/tissue_state.h"

namespace trocar::bench {
namespace {

using thesis1d2d::transverse_linear_solve;

std::string fmt(const char* f, double v) {
  char buf[96];
  std::snprintf(buf, sizeof buf, f, v);
  return buf;
}

// ---------------------------------------------------------------------------------------------
// appendix-a-central-load: chain V_-1 .. V_{2n+1} (2n + 3 nodes, spacing U), V_-1, V_0, V_2n,
// V_{2n+1} fixed, lateral load at V_n. (A.19): F/d_n = (2EI/U^3)(12n + 6)/(n^4 + 2n^3 + 2n^2 + n).
// The linearised transverse stiffness of a preloaded chain is exactly the sum of P/L couplings,
// so the linear solve must match (A.19) to round-off (tolerance 1e-9). The ratio to the
// clamped-clamped beam 192 EI/L^3 is n^2(2n+1) / (2(n+1)(n^2+n+1)) = 1 - 3/(2n) + ...: the
// n = 64 row is checked against 192 EI/L^3 with tolerance 3% (the O(3/(2n)) = 2.3% deficit).
// One row repeats n = 8 with the engine's nonlinear static solver at a load giving d ~ 1e-6 L.
void run_appendix_a(std::vector<ValidationRow>& out) {
  Material mat;
  mat.name = "beam";
  mat.young_modulus = 1.0e9;
  mat.density = 1000.0;
  mat.thickness = 1e-3;
  ParameterizationOptions opt;
  opt.section_width = 1e-2;
  const double ei = mat.young_modulus * opt.section_width * std::pow(mat.thickness, 3) / 12.0;
  const double u = 0.01;
  for (int n : {1, 2, 4, 8, 16, 32, 64}) {
    ChainDef def;
    def.node_count = 2 * n + 3;
    def.length = (2 * n + 2) * u;
    def.flexion_springs = true;
    auto model = build_chain(def);
    if (!model) {
      out.push_back(make_row("appendix-a-central-load", "wang-ch5", "build", 0, 1, 0, true,
                             model.error().message()));
      return;
    }
    auto rep = parameterize(*model, mat, Scheme::kWangCh5, opt);
    if (!rep) {
      out.push_back(make_row("appendix-a-central-load", "wang-ch5", "parameterize", 0, 1, 0, true,
                             rep.error().message()));
      return;
    }
    const std::int32_t nn = model->node_count();
    std::vector<char> fixed(static_cast<size_t>(nn), 0);
    fixed[0] = fixed[1] = fixed[static_cast<size_t>(nn - 2)] = fixed[static_cast<size_t>(nn - 1)] = 1;
    std::vector<double> fz(static_cast<size_t>(nn), 0.0);
    const size_t centre = static_cast<size_t>(n + 1);  // V_n
    fz[centre] = 1.0;
    const auto w = transverse_linear_solve(*model, fixed, fz);
    const double fd = w.empty() ? 0.0 : 1.0 / w[centre];
    const double nd = n;
    const double a19 = 2.0 * ei / (u * u * u) * (12 * nd + 6) /
                       (nd * nd * nd * nd + 2 * nd * nd * nd + 2 * nd * nd + nd);
    const double span = 2 * n * u;
    const double beam = 192.0 * ei / (span * span * span);
    out.push_back(make_row("appendix-a-central-load", "wang-ch5",
                           "F/d N/m, n=" + std::to_string(n) + " vs (A.19)", fd, a19, 1e-9));
    const bool limit_checked = n == 64;
    out.push_back(make_row("appendix-a-central-load", "wang-ch5",
                           "F/d N/m, n=" + std::to_string(n) + " vs 192EI/L^3", fd, beam,
                           limit_checked ? 0.03 : 0.0, limit_checked,
                           "ratio " + fmt("%.5f", fd / beam) + " (closed form " +
                               fmt("%.5f", nd * nd * (2 * nd + 1) /
                                               (2 * (nd + 1) * (nd * nd + nd + 1))) +
                               ")"));
    if (n == 8) {
      // engine static solver, full nonlinear spring law
      for (std::int32_t i : {0, 1, nn - 2, nn - 1})
        model->node_kind[static_cast<size_t>(i)] = NodeKind::kPinned;
      TissueState st = make_rest_state(*model);
      const double f = 1e-6 * span * a19;  // d ~ 1e-6 span
      st.external_force[centre] = Vec3{0, 0, f};
      StepInputs in;
      in.gravity = Vec3{0, 0, 0};
      const auto srep = solve_static(*model, st, in);
      const double d = st.pos[centre].z - model->node_rest_pos[centre].z;
      out.push_back(make_row("appendix-a-central-load", "wang-ch5",
                             "F/d N/m, n=8, solve_static vs (A.19)", d != 0.0 ? f / d : 0.0, a19,
                             1e-4, true,
                             srep.converged ? "nonlinear static, d/L=1e-6" : "static NOT converged"));
    }
  }
  // without preload the linear transverse stiffness is zero (singular): report it
  {
    ChainDef def;
    def.node_count = 19;
    def.length = 18 * u;
    auto model = build_chain(def);
    if (model && parameterize(*model, mat, Scheme::kNaive, opt)) {
      const std::int32_t nn = model->node_count();
      std::vector<char> fixed(static_cast<size_t>(nn), 0);
      fixed[0] = fixed[1] = fixed[static_cast<size_t>(nn - 2)] = fixed[static_cast<size_t>(nn - 1)] = 1;
      std::vector<double> fz(static_cast<size_t>(nn), 0.0);
      fz[9] = 1.0;
      const auto w = transverse_linear_solve(*model, fixed, fz);
      out.push_back(make_row("appendix-a-central-load", "naive",
                             "linear F/d N/m, n=8 (no preload)", w.empty() ? 0.0 : 1.0 / w[9], 0.0,
                             0.0, false, w.empty() ? "singular: zero linear stiffness" : ""));
    }
  }
}

// ---------------------------------------------------------------------------------------------
// chain-uniform: the Ch. 6 solver on a uniform 30-node chain (EI = U = 1, EA = 1), weights 1 on
// (6.15) and 100 on (6.20) (as squares), (6.23) hard. Interior preloads must approach
// (4, -2) EI/U^2: the shared notes' run gives 3.997 / -1.997 mid-chain; tolerance 1% at the
// middle (2% for the Hooke sum k1 + 4k2 = EA/U of (6.32), whose boundary layer is wider). The hard condition (6.23) must hold at every node (1e-9 relative to EI/U^2). A
// non-uniform chain (spacing 1 + 0.3 sin) checks the same hard condition.
void run_chain_uniform(std::vector<ValidationRow>& out) {
  Material mat;
  mat.name = "unit-beam";
  mat.young_modulus = 1.0;
  mat.density = 1.0;
  ParameterizationOptions opt;
  opt.beam_area = 1.0;
  opt.beam_inertia = 1.0;
  ChainDef def;
  def.node_count = 30;
  def.length = 29.0;
  auto model = build_chain(def);
  if (!model) {
    out.push_back(make_row("chain-uniform", "wang-ch6", "build", 0, 1, 0, true,
                           model.error().message()));
    return;
  }
  auto rep = parameterize(*model, mat, Scheme::kWangCh6, opt);
  if (!rep) {
    out.push_back(make_row("chain-uniform", "wang-ch6", "parameterize", 0, 1, 0, true,
                           rep.error().message()));
    return;
  }
  // mid-chain springs: structural 14-15, flexion 14-16
  double p1 = 0, p2 = 0, k1 = 0, k2 = 0;
  for (std::int32_t s = 0; s < model->spring_count(); ++s) {
    const auto& e = model->spring_nodes[static_cast<size_t>(s)];
    const int lo = std::min(e.a, e.b), hi = std::max(e.a, e.b);
    if (lo == 14 && hi == 15) {
      p1 = model->spring_preload[static_cast<size_t>(s)];
      k1 = model->spring_stiffness[static_cast<size_t>(s)];
    }
    if (lo == 14 && hi == 16) {
      p2 = model->spring_preload[static_cast<size_t>(s)];
      k2 = model->spring_stiffness[static_cast<size_t>(s)];
    }
  }
  out.push_back(make_row("chain-uniform", "wang-ch6", "mid structural P / (EI/U^2)", p1, 4.0, 0.01));
  out.push_back(make_row("chain-uniform", "wang-ch6", "mid flexion P / (EI/U^2)", p2, -2.0, 0.01));
  out.push_back(make_row("chain-uniform", "wang-ch6", "mid (k1 + 4 k2) / (EA/U)", k1 + 4 * k2, 1.0,
                         0.02, true, "(6.32) interior"));
  out.push_back(make_row("chain-uniform", "wang-ch6", "max rest imbalance / (EI/U^2)",
                         rep->rest_imbalance, 0.0, 1e-9, true, "(6.23) hard"));
  // ends: first structural / flexion spring (the notes: 0.98 and -0.98)
  double p_end1 = 0, p_end2 = 0;
  for (std::int32_t s = 0; s < model->spring_count(); ++s) {
    const auto& e = model->spring_nodes[static_cast<size_t>(s)];
    const int lo = std::min(e.a, e.b), hi = std::max(e.a, e.b);
    if (lo == 0 && hi == 1) p_end1 = model->spring_preload[static_cast<size_t>(s)];
    if (lo == 0 && hi == 2) p_end2 = model->spring_preload[static_cast<size_t>(s)];
  }
  out.push_back(make_row("chain-uniform", "wang-ch6", "end structural P / (EI/U^2)", p_end1, 4.0,
                         0.0, false, "boundary layer; equals -end flexion P by (6.23)"));
  out.push_back(make_row("chain-uniform", "wang-ch6", "end flexion P / (EI/U^2)", p_end2, -2.0, 0.0,
                         false, ""));
  // convergence toward (4, -2) along the chain: springs at distance j from the end
  for (int j : {2, 5, 10}) {
    double pj = 0;
    for (std::int32_t s = 0; s < model->spring_count(); ++s) {
      const auto& e = model->spring_nodes[static_cast<size_t>(s)];
      if (std::min(e.a, e.b) == j && std::max(e.a, e.b) == j + 1)
        pj = model->spring_preload[static_cast<size_t>(s)];
    }
    out.push_back(make_row("chain-uniform", "wang-ch6",
                           "structural P at node " + std::to_string(j) + " / (EI/U^2)", pj, 4.0,
                           0.0, false, "convergence away from the end"));
  }
  // non-uniform chain
  ChainDef nd;
  for (int i = 0; i < 25; ++i) {
    const double x = i == 0 ? 0.0 : nd.positions.back() + 1.0 + 0.3 * std::sin(1.7 * i);
    nd.positions.push_back(x);
  }
  auto nm = build_chain(nd);
  if (nm) {
    auto nrep = parameterize(*nm, mat, Scheme::kWangCh6, opt);
    if (nrep) {
      out.push_back(make_row("chain-uniform", "wang-ch6", "non-uniform: max rest imbalance",
                             nrep->rest_imbalance, 0.0, 1e-9, true, "(6.23) hard"));
      double kmin = 1e300;
      for (double k : nm->spring_stiffness) kmin = std::min(kmin, k);
      out.push_back(make_row("chain-uniform", "wang-ch6", "non-uniform: min k (>= 0)", kmin, 0.0,
                             0.0, false, kmin >= 0.0 ? "bound k >= 0 holds" : "NEGATIVE k"));
      out.back().checked = true;
      out.back().pass = kmin >= 0.0;
      double rmid = 0.0;
      for (int m = 4; m < 21; ++m) rmid = std::max(rmid, nrep->node_residual[static_cast<size_t>(m)]);
      out.push_back(make_row("chain-uniform", "wang-ch6",
                             "non-uniform: max interior residual (6.15/6.20/6.32)", rmid, 0.0, 0.0,
                             false, "over-determined: not exactly satisfiable"));
    } else {
      out.push_back(make_row("chain-uniform", "wang-ch6", "non-uniform parameterize", 0, 1, 0, true,
                             nrep.error().message()));
    }
  }
}

// ---------------------------------------------------------------------------------------------
// lattice-equilateral: equilateral lattice with Ch. 6 topology (striding flexion springs of
// length sqrt3 a). The closed-form preloads P_s = 8sqrt3 D/(3a), P_f = -8D/(3a) must satisfy all
// ten preload conditions at every interior node to 1e-10 (they hold exactly by symmetry). The
// cylindrical-bending energy per node (exact chord geometry, curvature rho a = 1e-3, k = 0 so
// only the rho^2 term of the preloads counts) must equal the plate's D A_m rho^2 / 2 for every
// direction phi; the O((rho a)^2) geometric error bounds the tolerance at 1e-5.
// The axisymmetric ratio 12/(9(1+nu)) of (6.88) is checked to 1e-4 (same geometry error).
void run_lattice_equilateral(std::vector<ValidationRow>& out) {
  Material mat;
  mat.name = "plate";
  mat.young_modulus = 1.0e11;
  mat.poisson_ratio = 0.3;
  mat.density = 1000.0;
  mat.thickness = 1e-3;
  const double d = mat.young_modulus * std::pow(mat.thickness, 3) /
                   (12.0 * (1.0 - mat.poisson_ratio * mat.poisson_ratio));
  const double a = 0.01;
  EquilateralDef def;
  def.cols = 12;
  def.rows = 12;
  def.spacing = a;
  def.flexion = false;
  auto model = build_equilateral(def);
  if (!model) {
    out.push_back(make_row("lattice-equilateral", "wang-ch6", "build", 0, 1, 0, true,
                           model.error().message()));
    return;
  }
  add_flexion_springs_2d(*model);
  const auto closed = equilateral_ch6_preloads(d, a);
  for (std::int32_t s = 0; s < model->spring_count(); ++s)
    model->spring_preload[static_cast<size_t>(s)] =
        model->spring_role[static_cast<size_t>(s)] == SpringRole::kFlexion ? closed.flexion
                                                                           : closed.structural;
  const auto area = node_areas_2d(*model);
  const double am = std::sqrt(3.0) / 2.0 * a * a;
  // interior: 6 structural + 6 flexion springs and the full area
  std::vector<std::int32_t> interior;
  {
    std::vector<int> count(static_cast<size_t>(model->node_count()), 0);
    for (const auto& e : model->spring_nodes) {
      count[static_cast<size_t>(e.a)]++;
      count[static_cast<size_t>(e.b)]++;
    }
    for (std::int32_t m = 0; m < model->node_count(); ++m)
      if (count[static_cast<size_t>(m)] == 12 && std::abs(area[static_cast<size_t>(m)] - am) < 1e-9 * am)
        interior.push_back(m);
  }
  double worst = 0.0;
  for (std::int32_t m : interior) {
    const auto r = preload_conditions_2d(*model, m, d, area[static_cast<size_t>(m)]);
    for (double v : r) worst = std::max(worst, std::abs(v));
  }
  out.push_back(make_row("lattice-equilateral", "wang-ch6",
                         "max |10 preload conditions| interior (" +
                             std::to_string(interior.size()) + " nodes)",
                         worst, 0.0, 1e-10, true, "closed form 8sqrt3D/(3a), -8D/(3a)"));
  // energy per node: exact chord geometry, star of the interior node
  const double rho = 1e-3 / a;
  const double pi = 3.14159265358979323846;
  const double dirs[6] = {0, pi / 3, 2 * pi / 3, pi, 4 * pi / 3, 5 * pi / 3};
  auto node_energy = [&](double phi, bool axisym) {
    double w = 0.0;
    for (int t = 0; t < 2; ++t)
      for (double b0 : dirs) {
        const double beta = b0 + (t == 1 ? pi / 6 : 0.0);
        const double u = t == 0 ? a : std::sqrt(3.0) * a;
        const double p = t == 0 ? closed.structural : closed.flexion;
        double len;
        if (axisym) {
          len = 2.0 / rho * std::sin(u * rho / 2.0);  // geodesic on the sphere keeps its length
        } else {
          const double along = u * std::cos(beta - phi), across = u * std::sin(beta - phi);
          const double chord = 2.0 / rho * std::sin(along * rho / 2.0);
          len = std::sqrt(chord * chord + across * across);
        }
        w += 0.5 * p * (len - u);  // half of each spring belongs to the node; k = 0
      }
    return w;
  };
  const double plate = 0.5 * d * am * rho * rho;
  for (int deg = 0; deg <= 90; deg += 15) {
    const double phi = deg * pi / 180.0;
    out.push_back(make_row("lattice-equilateral", "wang-ch6",
                           "cyl. bending energy/node / plate, phi=" + std::to_string(deg),
                           node_energy(phi, false) / plate, 1.0, 1e-5));
  }
  const double axi = node_energy(0, true) / (d * (1 + mat.poisson_ratio) * am * rho * rho);
  out.push_back(make_row("lattice-equilateral", "wang-ch6",
                         "axisym. bending energy/node / plate", axi,
                         12.0 / (9.0 * (1.0 + mat.poisson_ratio)), 1e-4, true,
                         "(6.88): 12/(9(1+nu)), exact only at nu = 1/3"));
  // the solver on the finite patch: the centre node's springs vs the closed form (reported)
  auto patch = build_equilateral(def);
  if (patch) {
    auto rep = parameterize(*patch, mat, Scheme::kWangCh6);
    if (rep) {
      // node nearest the centre
      Vec3 c{0, 0, 0};
      for (const auto& p : patch->node_rest_pos) c += p;
      c /= static_cast<double>(patch->node_count());
      std::int32_t best = 0;
      double bd = 1e300;
      for (std::int32_t m = 0; m < patch->node_count(); ++m) {
        const auto& p = patch->node_rest_pos[static_cast<size_t>(m)];
        const double dd = (p.x - c.x) * (p.x - c.x) + (p.y - c.y) * (p.y - c.y);
        if (dd < bd) {
          bd = dd;
          best = m;
        }
      }
      double ps = 0, pf = 0;
      int ns = 0, nf = 0;
      for (std::int32_t s = 0; s < patch->spring_count(); ++s) {
        const auto& e = patch->spring_nodes[static_cast<size_t>(s)];
        if (e.a != best && e.b != best) continue;
        if (patch->spring_role[static_cast<size_t>(s)] == SpringRole::kFlexion) {
          pf += patch->spring_preload[static_cast<size_t>(s)];
          ++nf;
        } else {
          ps += patch->spring_preload[static_cast<size_t>(s)];
          ++ns;
        }
      }
      if (ns) out.push_back(make_row("lattice-equilateral", "wang-ch6",
                                     "solver: centre structural P, N", ps / ns, closed.structural,
                                     0.0, false, "12x12 patch, boundary layer from the weights"));
      if (nf) out.push_back(make_row("lattice-equilateral", "wang-ch6",
                                     "solver: centre flexion P, N", pf / nf, closed.flexion, 0.0,
                                     false, ""));
      out.push_back(make_row("lattice-equilateral", "wang-ch6", "solver: max rest imbalance, N",
                             rep->rest_imbalance, 0.0, 1e-9 * closed.structural, true,
                             "(6.67)-(6.68) hard"));
      out.back().error = rep->rest_imbalance / closed.structural;
      out.back().tolerance = 1e-9;
      out.back().pass = out.back().error <= 1e-9;
    }
  }
}

// ---------------------------------------------------------------------------------------------
// appendix-e-fourier: the Fourier coefficients (E.1)-(E.51) of cos 2phi and cos 4phi against a
// 16 x 16 DFT (exact for these band-limited functions) at random spring directions. Corrected
// entries: tolerance 1e-12 (round-off). The printed (E.23), (E.32), (E.42), (E.50) are reported
// with their error. Every mode the table omits must vanish numerically (1e-12).
void run_appendix_e(std::vector<ValidationRow>& out) {
  std::mt19937 rng(2005);
  std::uniform_real_distribution<double> ua(0.0, 3.14159265358979323846);
  std::uniform_real_distribution<double> ub(-3.14159265358979323846, 3.14159265358979323846);
  double worst = 0.0, omitted = 0.0;
  double printed_err[4] = {0, 0, 0, 0};
  const thesis1d2d::FourierKey printed_keys[4] = {
      {'c', 2, 4}, {'c', 4, 4}, {'d', 2, 4}, {'d', 4, 4}};
  for (int sample = 0; sample < 8; ++sample) {
    const double al = ua(rng), be = ub(rng);
    const auto num = thesis1d2d::appendix_e_numeric(al, be, 16);
    const auto tab = thesis1d2d::appendix_e_table(al, be, false);
    const auto prt = thesis1d2d::appendix_e_table(al, be, true);
    for (const auto& [key, v] : num) {
      const auto it = tab.find(key);
      if (it == tab.end())
        omitted = std::max(omitted, std::abs(v));
      else
        worst = std::max(worst, std::abs(v - it->second));
    }
    for (int j = 0; j < 4; ++j)
      printed_err[j] = std::max(printed_err[j],
                                std::abs(prt.at(printed_keys[j]) - num.at(printed_keys[j])));
  }
  out.push_back(make_row("appendix-e-fourier", "wang-ch7",
                         "max |table - DFT| over 51 entries, 8 dirs", worst, 0.0, 1e-12, true,
                         "corrected (E.23),(E.32),(E.42),(E.50)"));
  out.push_back(make_row("appendix-e-fourier", "wang-ch7", "max |DFT| of modes not in the table",
                         omitted, 0.0, 1e-12));
  const char* names[4] = {"(E.23) c2,4", "(E.32) c4,4", "(E.42) d2,4", "(E.50) d4,4"};
  for (int j = 0; j < 4; ++j)
    out.push_back(make_row("appendix-e-fourier", "wang-ch7-printed",
                           std::string("max |printed - DFT| ") + names[j], printed_err[j], 0.0,
                           0.0, false, "printed ratio is wrong (erratum)"));
}

// ---------------------------------------------------------------------------------------------
// strip-cantilever: a beam strip (b = 1 cm, h = 1 mm, E = 1 GPa, L = 0.3 m) as a chain with
// flexion springs, clamped by pinning its first two nodes (V_-1, V_0 as in Appendix A; L is
// measured from their midpoint, where the central-difference slope is zero), tip load F giving
// d ~ 4e-3 L, static deflection by the engine's Newton
// solver. Reference F L^3 / (3 EI). Tolerance 2% at 31 intervals (the preloaded chain is a
// finite-difference Euler beam; its O(U/L) end error is ~1/N). Without preload the linear
// bending stiffness is zero and the strip sags until stretching carries the load: the ratio is
// reported (solve started from the preloaded equilibrium, since Newton is singular at flat).
void run_strip_cantilever(std::vector<ValidationRow>& out) {
  Material mat;
  mat.name = "strip";
  mat.young_modulus = 1.0e9;
  mat.density = 900.0;
  mat.thickness = 1e-3;
  ParameterizationOptions opt;
  opt.section_width = 1e-2;
  const double ei = mat.young_modulus * opt.section_width * std::pow(mat.thickness, 3) / 12.0;
  const double length = 0.3;
  const double force = 1e-4;
  const double reference = force * length * length * length / (3.0 * ei);
  for (int intervals : {31, 61}) {
    // pins at V_-1 and V_0: zero slope at their midpoint (the central-difference clamp), so the
    // free length is measured from there: L = (intervals + 1/2) U
    const double u = length / (intervals + 0.5);
    std::vector<Vec3> pre_pos;
    for (Scheme sch : {Scheme::kWangCh5, Scheme::kWangCh4, Scheme::kWangCh6, Scheme::kNaive}) {
      if (intervals != 31 && sch != Scheme::kWangCh5) continue;
      ChainDef def;
      def.node_count = intervals + 2;
      def.length = (intervals + 1) * u;
      auto model = build_chain(def);
      if (!model) return;
      auto rep = parameterize(*model, mat, sch, opt);
      const std::string sname = scheme_name(sch);
      if (!rep) {
        out.push_back(make_row("strip-cantilever", sname, "parameterize", 0, 1, 0, true,
                               rep.error().message()));
        continue;
      }
      model->node_kind[0] = NodeKind::kPinned;
      model->node_kind[1] = NodeKind::kPinned;
      TissueState st = make_rest_state(*model);
      const size_t tip = static_cast<size_t>(model->node_count() - 1);
      if (sch == Scheme::kNaive && !pre_pos.empty()) st.pos = pre_pos;
      StepInputs in;
      in.gravity = Vec3{0, 0, 0};
      StaticSolveSettings ss;
      ss.max_iterations = 200;
      // residual relative to the 1e-4 N load: 1e-5 (1e-9 N) is above the round-off of the
      // ~30 N preloads and 1e6 N/m axial springs, and moves the tip by < 1e-8 m (1e-5 relative)
      ss.relative_tolerance = 1e-5;
      if (sch == Scheme::kNaive) ss.max_iterations = 2000;
      // the free end contracts under its unbalanced preload (Ch. 5 boundary effect): settle
      // first without load so the deflection is measured from the settled shape
      double z0 = 0.0;
      if (sch != Scheme::kNaive) {
        solve_static(*model, st, in, ss);
        z0 = st.pos[tip].z;
      }
      st.external_force[tip] = Vec3{0, 0, -force};
      const auto srep = solve_static(*model, st, in, ss);
      const double defl = z0 - st.pos[tip].z;
      if (sch == Scheme::kWangCh5 && intervals == 31) pre_pos = st.pos;
      const std::string q = "tip deflection m, " + std::to_string(intervals) + " intervals";
      const bool checked = sch == Scheme::kWangCh5 || sch == Scheme::kWangCh6;
      std::string note =
          srep.converged ? "" : "static NOT converged (" + fmt("%.2g", srep.relative_residual) + "); ";
      if (sch == Scheme::kWangCh4)
        note += "Ch. 4 k's: the free end contracts by (P1+P2)/k1 = U/2 (boundary effect)";
      if (sch == Scheme::kNaive) note += "no preload: " + fmt("%.3g", defl / reference) + " x Euler-Bernoulli";
      out.push_back(make_row("strip-cantilever", sname, q, defl, reference, checked ? 0.02 : 0.0,
                             checked, note));
    }
  }
}

ValidationCaseRegistration reg_a{{"appendix-a-central-load",
                                  "App. A: preloaded chain, central load, F/d vs (A.19) and "
                                  "192EI/L^3",
                                  &run_appendix_a, false}};
ValidationCaseRegistration reg_chain{{"chain-uniform",
                                      "Ch. 6 solver on a uniform chain -> (4, -2) EI/U^2",
                                      &run_chain_uniform, false}};
ValidationCaseRegistration reg_lattice{{"lattice-equilateral",
                                        "Ch. 6 closed-form preloads on the equilateral lattice: "
                                        "ten conditions, bending energy per direction",
                                        &run_lattice_equilateral, false}};
ValidationCaseRegistration reg_e{{"appendix-e-fourier",
                                  "App. E Fourier coefficients vs a DFT (corrected entries)",
                                  &run_appendix_e, false}};
ValidationCaseRegistration reg_strip{{"strip-cantilever",
                                      "cantilevered preloaded strip vs F L^3/(3EI); no preload",
                                      &run_strip_cantilever, false}};

}  // namespace
}  // namespace trocar::bench
