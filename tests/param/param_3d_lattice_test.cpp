// Ch. 7 structured meshes: cubic lattice closed forms (7.69)-(7.73) with the corrected (7.70),
// the printed erratum, and the BCC uniform assignment. Tolerances are stated per check.
#include <catch2/catch.hpp>

#include <cmath>

#include "trocar/bench/thesis3d.h"
#include "trocar/mesh_builders.h"
#include "trocar/param_3d.h"
#include "trocar/parameterize.h"

using namespace trocar;

namespace {

Material solid(double nu = 0.25) {
  Material m;
  m.name = "solid";
  m.young_modulus = 1.0e6;  // Pa
  m.poisson_ratio = nu;
  m.density = 1000.0;  // kg/m^3
  return m;
}

TissueModel cube(bool face, bool body, int nodes = 5, double h = 0.025) {
  CubicLatticeDef def;
  def.nx = def.ny = def.nz = nodes;
  def.spacing = h;
  def.face_diagonals = face;
  def.body_diagonals = body;
  auto m = build_cubic_lattice(def);
  REQUIRE(m.ok());
  return std::move(m.value());
}

}  // namespace

TEST_CASE("cubic closed forms satisfy (7.69) and the corrected (7.59)", "[thesis3d]") {
  const double E = 2.0e5, h = 0.01;
  for (int variant = 0; variant < 3; ++variant) {
    const bool face = variant != 1, body = variant != 0;
    const CubicLatticeConstants k = cubic_lattice_constants(E, h, face, body, false);
    // (7.69) isotropy and k1 + 4k2 + 4k3 = 2Eh (the corrected (7.70)), exact up to round-off.
    CHECK(std::abs(3 * k.k1 - 3 * k.k2 - 8 * k.k3) <= 1e-12 * E * h);
    CHECK(k.k1 + 4 * k.k2 + 4 * k.k3 == Approx(2 * E * h).epsilon(1e-14));
    const CubicLatticeConstants p = cubic_lattice_constants(E, h, face, body, true);
    CHECK(p.k1 + 4 * p.k2 + 4 * p.k3 == Approx(4 * E * h).epsilon(1e-14));  // as printed
  }
  // The text's variants, corrected: (7.71) k1 = k2 = 2Eh/5; (7.72)-(7.73) k1 = 4Eh/5, k3 = 3Eh/10.
  const CubicLatticeConstants a = cubic_lattice_constants(E, h, true, false, false);
  CHECK(a.k1 == Approx(0.4 * E * h).epsilon(1e-14));
  CHECK(a.k2 == Approx(0.4 * E * h).epsilon(1e-14));
  CHECK(a.k3 == 0.0);
  const CubicLatticeConstants b = cubic_lattice_constants(E, h, false, true, false);
  CHECK(b.k1 == Approx(0.8 * E * h).epsilon(1e-14));
  CHECK(b.k3 == Approx(0.3 * E * h).epsilon(1e-14));
  // Printed (7.71): 4Eh/5; printed (7.72)-(7.73): 8Eh/5 and 3Eh/5.
  CHECK(cubic_lattice_constants(E, h, true, false, true).k1 == Approx(0.8 * E * h).epsilon(1e-14));
  CHECK(cubic_lattice_constants(E, h, false, true, true).k3 == Approx(0.6 * E * h).epsilon(1e-14));
}

TEST_CASE("cubic lattice boundary rule and interior residual", "[thesis3d]") {
  TissueModel m = cube(true, true);
  auto rep = parameterize(m, solid(), Scheme::kWangCh7);
  REQUIRE(rep.ok());
  const double E = 1.0e6, h = 0.025;
  const CubicLatticeConstants k = cubic_lattice_constants(E, h, true, true, false);
  // Every spring is k_type * (cells containing it) / (cells in the interior): check the set of
  // values that occur against the i/4, i/2 rule of Sec. 7.3.
  for (std::size_t s = 0; s < m.spring_nodes.size(); ++s) {
    const double L = m.spring_rest_length[s], kk = m.spring_stiffness[s];
    if (std::abs(L - h) < 1e-12) {
      const double i = kk / (k.k1 / 4);
      CHECK(std::abs(i - std::round(i)) < 1e-9);
      CHECK(std::round(i) >= 1);
      CHECK(std::round(i) <= 4);
    } else if (std::abs(L - std::sqrt(2.0) * h) < 1e-12) {
      const double i = kk / (k.k2 / 2);
      CHECK(std::abs(i - std::round(i)) < 1e-9);
      CHECK((std::round(i) == 1 || std::round(i) == 2));
    } else {
      CHECK(kk == Approx(k.k3).epsilon(1e-14));
    }
  }
  // Interior nodes: isotropy and (7.59) met to round-off; lumped masses sum to density * volume.
  auto vol = node_volumes_3d(m);
  REQUIRE(vol.ok());
  const Isotropy3dResidual res = isotropy_residual_3d(m, E, vol.value());
  int interior = 0;
  for (std::size_t n = 0; n < res.isotropy.size(); ++n) {
    if (res.boundary[n]) continue;
    ++interior;
    CHECK(res.isotropy[n] < 1e-13);
    CHECK(std::abs(res.stiffness[n]) < 1e-13);
  }
  CHECK(interior == 27);
  CHECK(total_mass(m) == Approx(1000.0 * 0.1 * 0.1 * 0.1).epsilon(1e-12));
  CHECK(rep->warnings.empty());  // nu = 0.25: nothing to warn about
}

TEST_CASE("4x4x4 cubic block: E_eff/E = 1 and nu = 1/4 corrected, 2 printed", "[thesis3d]") {
  // docs/thesis-ch6-ch7.md T9: linear static uniaxial test with free lateral faces.
  for (int variant = 0; variant < 3; ++variant) {
    const bool face = variant != 1, body = variant != 0;
    for (bool printed : {false, true}) {
      TissueModel m = cube(face, body);
      auto rep = parameterize(m, solid(), printed ? Scheme::kWangCh7Printed : Scheme::kWangCh7);
      REQUIRE(rep.ok());
      for (int axis = 0; axis < 3; ++axis) {
        const auto r = bench::thesis3d::uniaxial_linear(m, axis, 1e-3);
        REQUIRE(r.ok);
        CHECK(r.young / 1.0e6 == Approx(printed ? 2.0 : 1.0).epsilon(1e-6));
        CHECK(r.nu_lateral[0] == Approx(0.25).epsilon(1e-6));
        CHECK(r.nu_lateral[1] == Approx(0.25).epsilon(1e-6));
      }
    }
  }
}

TEST_CASE("edges-only lattice violates (7.69): nu = 0", "[thesis3d]") {
  // Negative control: the uniaxial test can tell an anisotropic lattice from an isotropic one.
  TissueModel m = cube(false, false);
  REQUIRE(parameterize(m, solid(), Scheme::kWangCh7).ok());
  const auto r = bench::thesis3d::uniaxial_linear(m, 0, 1e-3);
  REQUIRE(r.ok);
  CHECK(r.young / 1.0e6 == Approx(1.0).epsilon(1e-6));
  CHECK(std::abs(r.nu_lateral[0]) < 1e-9);
}

TEST_CASE("BCC uniform assignment: zero interior residual, E and nu = 1/4", "[thesis3d]") {
  BccLatticeDef def;
  def.nx = def.ny = def.nz = 5;
  def.spacing = 0.02;
  auto built = build_bcc_lattice(def);
  REQUIRE(built.ok());
  TissueModel m = std::move(built.value());
  auto rep = parameterize(m, solid(), Scheme::kBccUniform);
  REQUIRE(rep.ok());
  const BccLatticeConstants k = bcc_lattice_constants(1.0e6, 0.02, false);
  CHECK(k.k_axis == Approx(0.4 * 1.0e6 * 0.02).epsilon(1e-14));
  CHECK(k.k_diag == Approx(0.6 * 1.0e6 * 0.02).epsilon(1e-14));
  auto vol = node_volumes_3d(m);
  REQUIRE(vol.ok());
  const Isotropy3dResidual res = isotropy_residual_3d(m, 1.0e6, vol.value());
  // Nodes with the full BCC star (6 axis + 8 diagonal springs, not on the surface). Centres of
  // the cells at the boundary are not surface nodes but miss their outer axis neighbour, so their
  // star is incomplete and they are excluded here.
  std::vector<int> degree(m.node_rest_pos.size(), 0);
  for (const auto& e : m.spring_nodes) {
    ++degree[static_cast<std::size_t>(e.a)];
    ++degree[static_cast<std::size_t>(e.b)];
  }
  int interior = 0;
  for (std::size_t n = 0; n < res.isotropy.size(); ++n) {
    if (res.boundary[n] || degree[n] != 14) continue;
    ++interior;
    CHECK(res.isotropy[n] < 1e-13);
    CHECK(std::abs(res.stiffness[n]) < 1e-13);
    const NodeElasticity el = node_elasticity_3d(m, static_cast<std::int32_t>(n), vol.value()[n]);
    CHECK(el.young_x / 1.0e6 == Approx(1.0).epsilon(1e-10));
    CHECK(el.young_z / 1.0e6 == Approx(1.0).epsilon(1e-10));
    CHECK(el.nu_yx == Approx(0.25).epsilon(1e-10));
    CHECK(el.nu_zx == Approx(0.25).epsilon(1e-10));
  }
  CHECK(interior == 27 + 8);  // 3^3 interior corners + 2^3 inner centres
  // kWangCh7 on a BCC mesh is the same closed form.
  TissueModel m2 = std::move(build_bcc_lattice(def).value());
  REQUIRE(parameterize(m2, solid(), Scheme::kWangCh7).ok());
  for (std::size_t s = 0; s < m.spring_nodes.size(); ++s)
    CHECK(m2.spring_stiffness[s] == m.spring_stiffness[s]);
}

TEST_CASE("3D schemes warn when the material asks for nu != 1/4", "[thesis3d]") {
  TissueModel m = cube(true, false);
  auto rep = parameterize(m, solid(0.45), Scheme::kWangCh7);
  REQUIRE(rep.ok());
  bool warned = false;
  for (const auto& w : rep->warnings) warned = warned || w.find("nu = 1/4") != std::string::npos;
  CHECK(warned);
}
