// The tool-input hard cases of the catalogue (bench/src/stress_tools.cpp, the same functions
// `trocar stress` runs): a 10 cm pose jump in one tick, NaN and Inf poses, a frozen device while
// grasping, and 10x the device's maximum force through the haptic core.
#include <catch2/catch.hpp>

#include "stress_rows.h"

using trocar::bench::StressRow;

TEST_CASE("stress: a 10 cm tool pose jump in one tick") {
  const std::vector<StressRow> rows = stability2::run_case("tool-pose-jump");
  REQUIRE(rows.size() == 4);  // down and lateral, explicit and implicit tissue
  stability2::require_rows_pass(rows);
}

TEST_CASE("stress: NaN and Inf poses are rejected without poisoning the state") {
  const std::vector<StressRow> rows = stability2::run_case("tool-nan-pose");
  REQUIRE(rows.size() == 3);  // world (two integrators) and haptic core
  stability2::require_rows_pass(rows);
}

TEST_CASE("stress: a frozen device while grasping") {
  const std::vector<StressRow> rows = stability2::run_case("tool-frozen-device");
  REQUIRE(rows.size() == 2);
  stability2::require_rows_pass(rows);
}

TEST_CASE("stress: 10x the device's maximum force through the haptic core") {
  const std::vector<StressRow> rows = stability2::run_case("haptic-10x-force");
  REQUIRE(rows.size() == 2);
  stability2::require_rows_pass(rows);
}
