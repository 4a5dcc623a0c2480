// The 1D/2D validation cases of `trocar validate` (bench/src/validation_thesis_1d2d*.cpp): every
// checked row must meet its tolerance, and the key numbers are re-asserted here against their
// analytic values with the tolerances stated in the case comments.
#include <catch2/catch.hpp>

#include <cstdio>
#include <string>

#include "trocar/bench/thesis1d2d.h"
#include "trocar/bench/validation.h"

using trocar::bench::ValidationRow;

namespace {

std::vector<ValidationRow> run_case(const std::string& name) {
  const auto* c = trocar::bench::find_validation_case(name);
  REQUIRE(c != nullptr);
  std::vector<ValidationRow> rows;
  c->run(rows);
  for (const auto& r : rows)
    std::printf("%-24s %-18s %-48s %14.8g %14.8g %10.3g %s %s\n", r.case_name.c_str(),
                r.scheme.c_str(), r.quantity.c_str(), r.measured, r.reference, r.error,
                r.checked ? (r.pass ? "pass" : "FAIL") : "rep", r.note.c_str());
  return rows;
}

const ValidationRow* find_row(const std::vector<ValidationRow>& rows, const std::string& scheme,
                              const std::string& quantity) {
  for (const auto& r : rows)
    if (r.scheme == scheme && r.quantity == quantity) return &r;
  return nullptr;
}

void require_all_checked_pass(const std::vector<ValidationRow>& rows) {
  REQUIRE_FALSE(rows.empty());
  for (const auto& r : rows) {
    INFO(r.case_name << " " << r.scheme << " " << r.quantity << ": measured " << r.measured
                     << " reference " << r.reference << " " << r.note);
    if (r.checked) CHECK(r.pass);
  }
}

}  // namespace

TEST_CASE("validate appendix-a-central-load", "[thesis][validate]") {
  const auto rows = run_case("appendix-a-central-load");
  require_all_checked_pass(rows);
  // (A.19) recomputed here: E = 1e9, b = 1 cm, h = 1 mm, U = 1 cm
  const double ei = 1e9 * 1e-2 * 1e-9 / 12.0, u = 0.01;
  for (int n : {1, 2, 4, 8, 16, 32, 64}) {
    const double nd = n;
    const double a19 = 2 * ei / (u * u * u) * (12 * nd + 6) / (nd * nd * nd * nd + 2 * nd * nd * nd + 2 * nd * nd + nd);
    const auto* r = find_row(rows, "wang-ch5", "F/d N/m, n=" + std::to_string(n) + " vs (A.19)");
    REQUIRE(r != nullptr);
    CHECK(r->measured == Approx(a19).epsilon(1e-9));
    // ratio to the clamped-clamped beam: n^2 (2n+1) / (2 (n+1)(n^2+n+1))
    const double span = 2 * n * u;
    CHECK(r->measured / (192 * ei / (span * span * span)) ==
          Approx(nd * nd * (2 * nd + 1) / (2 * (nd + 1) * (nd * nd + nd + 1))).epsilon(1e-9));
  }
  const auto* nl = find_row(rows, "wang-ch5", "F/d N/m, n=8, solve_static vs (A.19)");
  REQUIRE(nl != nullptr);
  CHECK(nl->error < 1e-4);
}

TEST_CASE("validate chain-uniform", "[thesis][validate]") {
  const auto rows = run_case("chain-uniform");
  require_all_checked_pass(rows);
  // interior values toward (4, -2) EI/U^2 (EI = U = 1), 1%
  CHECK(find_row(rows, "wang-ch6", "mid structural P / (EI/U^2)")->measured == Approx(4.0).epsilon(0.01));
  CHECK(find_row(rows, "wang-ch6", "mid flexion P / (EI/U^2)")->measured == Approx(-2.0).epsilon(0.01));
  // (6.23) at the end node: first structural and flexion preloads cancel
  CHECK(find_row(rows, "wang-ch6", "end structural P / (EI/U^2)")->measured ==
        Approx(-find_row(rows, "wang-ch6", "end flexion P / (EI/U^2)")->measured).epsilon(1e-9));
}

TEST_CASE("validate lattice-equilateral", "[thesis][validate]") {
  const auto rows = run_case("lattice-equilateral");
  require_all_checked_pass(rows);
  for (int deg = 0; deg <= 90; deg += 15) {
    const auto* r = find_row(rows, "wang-ch6", "cyl. bending energy/node / plate, phi=" + std::to_string(deg));
    REQUIRE(r != nullptr);
    CHECK(r->measured == Approx(1.0).epsilon(1e-5));
  }
  CHECK(find_row(rows, "wang-ch6", "axisym. bending energy/node / plate")->measured ==
        Approx(12.0 / (9.0 * 1.3)).epsilon(1e-4));
}

TEST_CASE("validate appendix-e-fourier", "[thesis][validate]") {
  const auto rows = run_case("appendix-e-fourier");
  require_all_checked_pass(rows);
  // the printed ratios of (E.23), (E.32), (E.42), (E.50) must be detectably wrong
  for (const char* q : {"max |printed - DFT| (E.23) c2,4", "max |printed - DFT| (E.32) c4,4",
                        "max |printed - DFT| (E.42) d2,4", "max |printed - DFT| (E.50) d4,4"})
    CHECK(find_row(rows, "wang-ch7-printed", q)->measured > 1e-3);
}

TEST_CASE("Appendix E table entries against a direct DFT", "[thesis][validate]") {
  // one fixed direction, every entry, corrected and printed
  const double al = 0.7, be = -1.1;
  const auto num = trocar::bench::thesis1d2d::appendix_e_numeric(al, be, 16);
  const auto tab = trocar::bench::thesis1d2d::appendix_e_table(al, be, false);
  CHECK(tab.size() == 51);
  for (const auto& [key, v] : tab) CHECK(v == Approx(num.at(key)).margin(1e-13));
  const auto prt = trocar::bench::thesis1d2d::appendix_e_table(al, be, true);
  CHECK(std::abs(prt.at({'c', 2, 4}) - num.at({'c', 2, 4})) > 1e-3);
}

TEST_CASE("validate strip-cantilever", "[thesis][validate]") {
  const auto rows = run_case("strip-cantilever");
  require_all_checked_pass(rows);
  // F L^3 / (3 EI): F = 1e-4 N, L = 0.3 m, EI = 1e9 * 1e-2 * 1e-9 / 12
  const double ref = 1e-4 * 0.027 / (3 * 1e9 * 1e-2 * 1e-9 / 12.0);
  CHECK(find_row(rows, "wang-ch5", "tip deflection m, 31 intervals")->measured == Approx(ref).epsilon(0.02));
  CHECK(find_row(rows, "wang-ch6", "tip deflection m, 31 intervals")->measured == Approx(ref).epsilon(0.02));
  // without preload the strip is far off: more than 10x the Euler-Bernoulli deflection
  CHECK(find_row(rows, "naive", "tip deflection m, 31 intervals")->measured > 10 * ref);
}

// Sec. 6.4.1: the four plates (about 2 s each). The small-deflection MSD answer must be within the
// paper's own error against FEM (7.8 / 28 / 16 / 45 %), and the unpreloaded model far worse.
TEST_CASE("validate the Sec. 6.4.1 plates against the paper's errors", "[thesis][validate]") {
  const struct {
    const char* name;
    double paper;
  } cases[] = {{"plate-corner", 0.078},
               {"plate-pressure", 0.28},
               {"plate-hole-corner", 0.16},
               {"plate-hole-pressure", 0.45}};
  for (const auto& c : cases) {
    INFO(c.name);
    const auto rows = run_case(c.name);
    require_all_checked_pass(rows);
    const auto* lin = find_row(rows, "wang-ch6", "max |w| m, linearised MSD (small deflection)");
    REQUIRE(lin != nullptr);
    CHECK(lin->error <= c.paper);
    CHECK(lin->tolerance == c.paper);
    const auto* ref = find_row(rows, "fem-morley", "max |w| m, 4x-refined vs 16x-refined");
    REQUIRE(ref != nullptr);
    CHECK(ref->error < 0.002);  // the reference's own discretisation error is negligible
    const auto* none = find_row(rows, "wang-ch6-no-preload", "max |w| m, static, P = 0");
    REQUIRE(none != nullptr);
    CHECK(none->error > 10.0);  // the paper: 19-39 times off without preload
  }
}
