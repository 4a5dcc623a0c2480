// `trocar bench fem-convergence`: the convergence tables of the 4- and 10-node tetrahedra quoted in
// trocar/fem.h and docs/accuracy.md (cantilever against Timoshenko, torsion against T L / (G J)),
// as relative errors of the work-conjugate and the mean-node displacement. It was a hidden test
// case that asserted nothing; the asserted convergence checks stay in tests/fem.
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "trocar/bench/benchmark.h"
#include "trocar/bench/fem_cases.h"

namespace trocar::bench {
namespace {

int run_fem_convergence(const std::vector<std::string>& args) {
  if (!args.empty()) {
    std::fprintf(stderr, "trocar bench fem-convergence: takes no options\n");
    return 2;
  }
  using namespace trocar;

  const auto lin = FemElementOrder::kLinear;
  const auto quad = FemElementOrder::kQuadratic;
  const auto f = FemFormulation::kLinear;
  {
    const double L = 0.1, b = 0.01, h = 0.01, E = 1e5, F = 1e-3;
    for (double nu : {0.0, 0.3}) {
      const double ref = fem_cases::timoshenko_tip(L, b, h, E, nu, F);
      std::printf(
          "cantilever L/h = 10, nu = %.1f, vs Timoshenko %.6e m (work-conjugate / mean-node "
          "error)\n",
          nu, ref);
      for (int n : {2, 4, 6}) {
        const auto r = fem_cases::cantilever_run(L, b, h, 10 * n, n, n, E, nu, F, f, lin);
        std::printf("  T4  n = %d  nodes %6d  %+8.4f %%  %+8.4f %%\n", n, r.nodes,
                    100 * (r.work_w / ref - 1), 100 * (r.mean_node_w / ref - 1));
      }
      for (int n : {1, 2, 3}) {
        const auto r = fem_cases::cantilever_run(L, b, h, 10 * n, n, n, E, nu, F, f, quad);
        std::printf("  T10 n = %d  nodes %6d  %+8.4f %%  %+8.4f %%\n", n, r.nodes,
                    100 * (r.work_w / ref - 1), 100 * (r.mean_node_w / ref - 1));
      }
    }
  }
  {
    const double T = 1e-4, R = 0.005, L = 0.015, E = 1e5, nu = 0.3;
    const double ref = T * L / (E / (2 * (1 + nu)) * std::acos(-1.0) * R * R * R * R / 2.0);
    std::printf("torsion R = 5 mm, L = 15 mm, vs T L/(G J) (work-conjugate / mean-node error)\n");
    for (int l : {1, 2, 4}) {
      const auto r = fem_cases::torsion_run(R, L, 2 * l, 12 * l, 3 * l, E, nu, T, f, lin, false);
      std::printf("  T4  level %d (%d, %d, %d)  nodes %6d  %+8.4f %%  %+8.4f %%\n", l, 2 * l,
                  12 * l, 3 * l, r.nodes, 100 * (r.work_twist / ref - 1),
                  100 * (r.mean_node_twist / ref - 1));
    }
    for (int curved = 1; curved >= 0; --curved)
      for (int l : {1, 2, 3}) {
        const auto r = fem_cases::torsion_run(R, L, l, 8 * l, 2 * l, E, nu, T, f, quad, curved);
        std::printf("  T10 %s l %d (%d, %d, %d)  nodes %6d  %+8.4f %%  %+8.4f %%\n",
                    curved ? "curved  " : "straight", l, l, 8 * l, 2 * l, r.nodes,
                    100 * (r.work_twist / ref - 1), 100 * (r.mean_node_twist / ref - 1));
      }
  }
  return 0;
}

BenchmarkRegistration reg{{"fem-convergence", "convergence tables of 4- and 10-node tets (cantilever, torsion)",
                           "usage: trocar bench fem-convergence\n"
                           "  Prints the mesh-convergence tables of docs/accuracy.md (about 1 min).",
                           &run_fem_convergence}};

}  // namespace
}  // namespace trocar::bench
