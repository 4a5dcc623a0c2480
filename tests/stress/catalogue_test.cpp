// Every hard case of the catalogue (the same functions `trocar stress` runs) meets its criteria.
#include <catch2/catch.hpp>

#include "trocar/bench/stress.h"

using namespace trocar::bench;

namespace {
std::vector<StressRow> run_case(const char* name) {
  const StressCase* c = find_stress_case(name);
  REQUIRE(c != nullptr);
  std::vector<StressRow> rows;
  c->run(rows);
  REQUIRE_FALSE(rows.empty());
  return rows;
}

void require_all_pass(const char* name) {
  for (const StressRow& r : run_case(name)) {
    INFO(r.case_name << " / " << r.integrator << ": energy ratio " << r.energy_ratio
                     << ", max displacement " << r.max_displacement << " m (bound "
                     << r.displacement_bound << "), " << r.note);
    CHECK(r.recovered);
    CHECK(r.energy_ratio <= 1.0);
    CHECK(r.max_displacement <= r.displacement_bound);
    CHECK(r.pass);
    // every MSD row carries its stable-step estimate (the damping part of it is a Gershgorin
    // bound, so explicit rows may run somewhat above it and still be stable: compress-10pct)
    CHECK(r.stable_dt > 0.0);
  }
}
}  // namespace

TEST_CASE("stress: stiff springs under backward Euler") { require_all_pass("stiff-implicit"); }
TEST_CASE("stress: block compressed to 10%") { require_all_pass("compress-10pct"); }
TEST_CASE("stress: block stretched to 300%") { require_all_pass("stretch-300pct"); }
TEST_CASE("stress: sheet folded on itself") { require_all_pass("sheet-fold"); }
TEST_CASE("stress: coincident nodes and degenerate triangles") { require_all_pass("coincident-nodes"); }
TEST_CASE("stress: mass ratio 1:1e4") { require_all_pass("mass-ratio-1e4"); }
TEST_CASE("stress: pinned and driven nodes") { require_all_pass("pinned-and-driven"); }
TEST_CASE("stress: 1e6 steps of a damped lattice") { require_all_pass("long-run-1e6"); }

TEST_CASE("stress: explicit integrators above their limit are rescued by the guard") {
  for (const StressRow& r : run_case("explicit-over-limit")) {
    INFO(r.integrator << ": " << r.note);
    CHECK(r.guard_interventions > 0);
    CHECK(r.dt > 2.9 * r.stable_dt);  // the case really asks for 3x the estimate
    CHECK(r.recovered);
    CHECK(r.pass);
  }
}

TEST_CASE("every MSD case tested above is registered with trocar stress") {
  // cases from other files (FEM, instruments, haptics) are tested in tests/stress
  const std::vector<std::string> tested = {"stiff-implicit", "compress-10pct", "stretch-300pct",
                                           "sheet-fold", "coincident-nodes", "mass-ratio-1e4",
                                           "pinned-and-driven", "long-run-1e6", "explicit-over-limit"};
  for (const auto& t : tested) {
    INFO(t);
    CHECK(find_stress_case(t) != nullptr);
  }
  CHECK(stress_cases().size() >= tested.size());
}
