// trocar bench projective: the implicit step at about 3k nodes, Newton (implicit-euler, CG)
// against the prefactored quasi-Newton (projective), with the difference of each from a
// tightly converged backward-Euler reference after the same steps.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "trocar/bench/benchmark.h"
#include "trocar/mesh_builders.h"
#include "trocar/step.h"

namespace trocar::bench {
namespace {

// 15 x 15 x 14 cubic lattice (3150 nodes), 5 mm, tissue-like: k = E L with E = 10 kPa, rho = 1000,
// bottom layer pinned, gravity on, a little damping; a compressed start so the steps do work
TissueModel lattice() {
  CubicLatticeDef d;
  d.nx = 15;
  d.ny = 15;
  d.nz = 14;
  d.spacing = 0.005;
  TissueModel m = std::move(build_cubic_lattice(d).value());
  for (std::size_t i = 0; i < m.node_rest_pos.size(); ++i) {
    m.node_mass[i] = 1000.0 * 0.005 * 0.005 * 0.005;
    m.node_damping[i] = 1e-4;
    if (m.node_rest_pos[i].z < 1e-9) m.node_kind[i] = NodeKind::kPinned;
  }
  for (std::size_t e = 0; e < m.spring_nodes.size(); ++e) {
    m.spring_stiffness[e] = 10e3 * m.spring_rest_length[e];
    m.spring_damping[e] = 1e-3;
  }
  return m;
}

struct Run {
  std::string name;
  double ms_median = 0, ms_p99 = 0, err = 0;
  double iterations = 0;
  int factorizations = 0;
};

Run run(const TissueModel& m, const StepSettings& s, const std::string& name, int steps,
        std::vector<Vec3>* final_pos) {
  TissueState st = make_rest_state(m);
  for (std::size_t i = 0; i < st.pos.size(); ++i) st.pos[i].z *= 0.9;  // squeezed 10 %
  StepWorkspace ws;
  StepInputs in;
  std::vector<double> t;
  Run r;
  r.name = name;
  for (int k = 0; k < steps; ++k) {
    const auto t0 = std::chrono::steady_clock::now();
    const StepReport rep = step(m, st, in, s, ws);
    t.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
    r.iterations += rep.newton_iterations;
    r.factorizations += rep.factorizations;
  }
  std::sort(t.begin(), t.end());
  r.ms_median = t[t.size() / 2];
  r.ms_p99 = t[static_cast<std::size_t>(0.99 * static_cast<double>(t.size() - 1))];
  r.iterations /= steps;
  *final_pos = st.pos;
  return r;
}

int run_projective(const std::vector<std::string>& args) {
  int steps = 30;
  for (std::size_t i = 0; i + 1 < args.size(); ++i)
    if (args[i] == "--steps") steps = std::max(2, std::atoi(args[i + 1].c_str()));
  const TissueModel m = lattice();
  StepSettings ref;
  ref.integrator = Integrator::kImplicitEuler;
  ref.implicit.max_newton_iterations = 8;
  ref.implicit.newton_tolerance = 1e-9;
  ref.implicit.max_linear_iterations = 3000;
  ref.implicit.linear_tolerance = 1e-12;
  std::vector<Vec3> xref, x;
  run(m, ref, "reference", steps, &xref);
  double scale = 0.0;
  for (std::size_t i = 0; i < xref.size(); ++i) scale = std::max(scale, std::abs(xref[i].z - m.node_rest_pos[i].z));
  std::vector<Run> rows;
  StepSettings newton;  // today's default implicit step (4 Newton iterations, Jacobi-CG)
  newton.integrator = Integrator::kImplicitEuler;
  rows.push_back(run(m, newton, "implicit-euler (Newton, CG)", steps, &x));
  auto err = [&](const std::vector<Vec3>& p) {
    double e = 0.0;
    for (std::size_t i = 0; i < p.size(); ++i) e = std::max(e, norm(p[i] - xref[i]));
    return e;
  };
  rows.back().err = err(x);
  for (const int iters : {6, 12, 24}) {
    StepSettings p;
    p.integrator = Integrator::kProjective;
    p.projective.max_iterations = iters;
    rows.push_back(run(m, p, "projective (" + std::to_string(iters) + " iterations)", steps, &x));
    rows.back().err = err(x);
  }
  std::printf("%d nodes, %d springs, %d steps of 1 ms; largest displacement of the reference %.3g mm\n",
              m.node_count(), m.spring_count(), steps, scale * 1e3);
  std::printf("%-36s %10s %10s %12s %10s %14s %9s\n", "integrator", "median ms", "p99 ms", "iter/step",
              "factors", "max |x-x_ref|", "speedup");
  for (const Run& r : rows)
    std::printf("%-36s %10.3f %10.3f %12.1f %10d %11.3g mm %8.1fx\n", r.name.c_str(), r.ms_median, r.ms_p99,
                r.iterations, r.factorizations, r.err * 1e3, rows.front().ms_median / r.ms_median);
  return 0;
}

BenchmarkRegistration reg{{"projective", "implicit step at 3k nodes: Newton vs the prefactored projective step",
                           "usage: trocar bench projective [--steps N]\n"
                           "A 15 x 15 x 14 lattice (3150 nodes, 5 mm, 10 kPa), released from a 10 % squeeze;\n"
                           "each integrator's step time and its distance from a converged backward-Euler run.",
                           &run_projective}};

}  // namespace
}  // namespace trocar::bench
