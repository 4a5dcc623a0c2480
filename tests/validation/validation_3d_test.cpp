// The 3D validation cases of `trocar validate` (bench/src/validation_thesis_3d*.cpp): every
// checked row of the quick cases must pass its stated tolerance. The slow cases (paper
// experiments with nonlinear static solves) run under the hidden tag [.thesis3d-slow].
#include <catch2/catch.hpp>

#include <cstdio>
#include <string>
#include <vector>

#include "trocar/bench/validation.h"

using trocar::bench::ValidationRow;

namespace {

std::vector<ValidationRow> run_case(const char* name) {
  const auto* c = trocar::bench::find_validation_case(name);
  REQUIRE(c != nullptr);
  std::vector<ValidationRow> rows;
  c->run(rows);
  return rows;
}

void check_rows(const std::vector<ValidationRow>& rows, bool print) {
  REQUIRE(!rows.empty());
  for (const auto& r : rows) {
    if (print)
      std::printf("%-16s %-17s %-58s %14.8g %14.8g %9.2e %8.1e %s %s\n", r.case_name.c_str(),
                  r.scheme.c_str(), r.quantity.c_str(), r.measured, r.reference, r.error,
                  r.tolerance, r.checked ? (r.pass ? "pass" : "FAIL") : "-", r.note.c_str());
    if (!r.checked) continue;
    INFO(r.case_name << " / " << r.scheme << " / " << r.quantity << ": measured " << r.measured
                     << ", reference " << r.reference << ", error " << r.error << ", tolerance "
                     << r.tolerance << " " << r.note);
    CHECK(r.pass);
  }
}

}  // namespace

TEST_CASE("validate cube-structured: corrected E_eff/E = 1, printed 2, nu = 1/4", "[thesis3d]") {
  const auto rows = run_case("cube-structured");
  check_rows(rows, false);
  int erratum = 0;
  for (const auto& r : rows) erratum += r.scheme == "wang-ch7-printed" && r.reference == 2.0;
  CHECK(erratum == 9);  // 3 variants x 3 axes
}

TEST_CASE("validate cube-bcc: zero interior residual, homogenized E and nu", "[thesis3d]") {
  check_rows(run_case("cube-bcc"), false);
}

TEST_CASE("validate tet-isotropy: hard stiffness condition and k >= 0", "[thesis3d]") {
  check_rows(run_case("tet-isotropy"), false);
}

TEST_CASE("print every 3D case (slow)", "[.thesis3d-slow]") {
  for (const char* name : {"cube-structured", "cube-bcc", "tet-isotropy", "cube-stretch",
                           "shaft-stretch", "shaft-torsion", "tet-lsq-timing"})
    check_rows(run_case(name), true);
}
