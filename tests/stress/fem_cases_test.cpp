// The FEM hard cases of the catalogue (bench/src/stress_fem.cpp, the same functions `trocar stress`
// runs): inverted tets for linear and corotational FEM (4- and 10-node tets) and for a bcc-uniform
// MSD lattice, and a near-incompressible (nu = 0.499) cantilever. Every row meets the pass criteria.
#include <catch2/catch.hpp>

#include "stress_rows.h"

using trocar::bench::StressRow;

TEST_CASE("stress: inverted tets in linear and corotational FEM recover") {
  const std::vector<StressRow> rows = stability2::run_case("fem-inverted");
  REQUIRE(rows.size() == 8);  // implicit Euler and static, both formulations, 4- and 10-node
  stability2::require_rows_pass(rows);
}

TEST_CASE("stress: near-incompressible FEM (nu = 0.499) stays finite and passive") {
  const std::vector<StressRow> rows = stability2::run_case("fem-nu-0499");
  REQUIRE(rows.size() == 8);
  stability2::require_rows_pass(rows);
}

TEST_CASE("stress: inverted tets in a bcc-uniform MSD lattice") {
  const std::vector<StressRow> rows = stability2::run_case("msd-bcc-inverted");
  REQUIRE(rows.size() == 2);
  stability2::require_rows_pass(rows);
}
