// The analytic spring stiffness (with the preload's geometric term) against central differences.
#include <catch2/catch.hpp>

#include <random>

#include "trocar/spring_jacobian.h"

using namespace trocar;

TEST_CASE("spring Jacobian with preload matches central finite differences to 1e-6") {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int trial = 0; trial < 50; ++trial) {
    const Vec3 xa{u(rng), u(rng), u(rng)};
    const Vec3 xb = xa + Vec3{u(rng), u(rng), u(rng)} * 0.05 + Vec3{0.02, 0, 0};
    const double rest = 0.04 * (1.0 + 0.5 * u(rng));  // m
    const double k = 100.0 * (1.0 + u(rng));           // N/m
    const double p = 3.0 * u(rng);                     // N, tension or compression
    const Mat3 j = spring_stiffness_block(xa, xb, rest, k, p);
    const double h = 1e-6;
    double max_err = 0.0, max_entry = 0.0;
    for (int c = 0; c < 3; ++c) {
      Vec3 plus = xb, minus = xb;
      plus[c] += h;
      minus[c] -= h;
      const Vec3 d = (spring_force_on_a(xa, plus, rest, k, p) -
                      spring_force_on_a(xa, minus, rest, k, p)) / (2.0 * h);
      for (int r = 0; r < 3; ++r) {
        max_err = std::max(max_err, std::abs(d[r] - j(r, c)));
        max_entry = std::max(max_entry, std::abs(j(r, c)));
      }
    }
    CHECK(max_err / max_entry < 1e-6);
  }
}

TEST_CASE("a preloaded spring at rest length has transverse stiffness P / L") {
  const Vec3 xa{0, 0, 0}, xb{0.1, 0, 0};
  const Mat3 j = spring_stiffness_block(xa, xb, 0.1, 50.0, 2.0);
  CHECK(j(0, 0) == Approx(50.0));
  CHECK(j(1, 1) == Approx(2.0 / 0.1));
  CHECK(j(2, 2) == Approx(2.0 / 0.1));
  // compression clamped for SPD Newton matrices
  const Mat3 jc = spring_stiffness_block(xa, xb, 0.1, 50.0, -2.0, true);
  CHECK(jc(1, 1) == Approx(0.0).margin(1e-12));
}
