// Runs a registered stress case and asserts every row's pass criteria (shared by the tests here).
#pragma once

#include <catch2/catch.hpp>

#include <vector>

#include "trocar/bench/stress.h"

namespace stability2 {

inline std::vector<trocar::bench::StressRow> run_case(const char* name) {
  const trocar::bench::StressCase* c = trocar::bench::find_stress_case(name);
  REQUIRE(c != nullptr);
  std::vector<trocar::bench::StressRow> rows;
  c->run(rows);
  REQUIRE_FALSE(rows.empty());
  return rows;
}

inline void require_rows_pass(const std::vector<trocar::bench::StressRow>& rows) {
  for (const trocar::bench::StressRow& r : rows) {
    INFO(r.case_name << " / " << r.integrator << ": energy ratio " << r.energy_ratio
                     << ", max displacement " << r.max_displacement << " (bound "
                     << r.displacement_bound << "), " << r.note);
    CHECK_FALSE(r.nan_seen);
    CHECK(r.recovered);
    CHECK(r.energy_ratio <= 1.0);
    CHECK(r.max_displacement <= r.displacement_bound);
    CHECK(r.pass);
  }
}

}  // namespace stability2
