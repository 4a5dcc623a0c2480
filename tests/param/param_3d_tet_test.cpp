// Ch. 7 unstructured tets: the least-squares solve meets its hard conditions ((7.59) at every
// node, k >= 0), improves on uniform k, finds the exact BCC assignment in the bulk, and fills
// masses from density * volume.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>

#include "trocar/bench/thesis3d.h"
#include "trocar/mesh_builders.h"
#include "trocar/param_3d.h"
#include "trocar/parameterize.h"

using namespace trocar;

namespace {

Material solid() {
  Material m;
  m.name = "solid";
  m.young_modulus = 1.0e6;
  m.poisson_ratio = 0.25;
  m.density = 1000.0;
  return m;
}

double mean_isotropy(const TissueModel& m) {
  auto vol = node_volumes_3d(m);
  REQUIRE(vol.ok());
  const Isotropy3dResidual r = isotropy_residual_3d(m, 1.0e6, vol.value());
  double s = 0.0;
  for (double v : r.isotropy) s += v;
  return s / static_cast<double>(r.isotropy.size());
}

}  // namespace

TEST_CASE("tet least squares: stiffness condition exact, k >= 0, masses", "[thesis3d]") {
  auto mesh = bench::thesis3d::jittered_bcc(5, 0.02, 0.1, 3u);
  REQUIRE(mesh.ok());
  TissueModel m = std::move(mesh.value());
  auto rep = parameterize(m, solid(), Scheme::kWangCh7);
  REQUIRE(rep.ok());
  CHECK(rep->warnings.empty());
  REQUIRE(rep->node_residual.size() == m.node_rest_pos.size());
  auto vol = node_volumes_3d(m);
  REQUIRE(vol.ok());
  const Isotropy3dResidual r = isotropy_residual_3d(m, 1.0e6, vol.value());
  for (std::size_t n = 0; n < r.stiffness.size(); ++n) CHECK(std::abs(r.stiffness[n]) < 1e-10);
  for (double k : m.spring_stiffness) CHECK(k >= 0.0);
  for (double p : m.spring_preload) CHECK(p == 0.0);
  // Lumped masses: density * V_m, summing to density * (0.08 m)^3 (the box keeps its faces).
  CHECK(total_mass(m) == Approx(1000.0 * 0.08 * 0.08 * 0.08).epsilon(1e-10));
  // Better than uniform k on the same mesh (whose isotropy residual is the baseline).
  TissueModel naive = m;
  REQUIRE(parameterize(naive, solid(), Scheme::kNaive).ok());
  CHECK(mean_isotropy(m) < 0.8 * mean_isotropy(naive));
}

TEST_CASE("tet least squares on the BCC lattice recovers 2Eh/5, 3Eh/5 in the bulk", "[thesis3d]") {
  BccLatticeDef def;
  def.nx = def.ny = def.nz = 7;
  def.spacing = 0.02;
  auto built = build_bcc_lattice(def);
  REQUIRE(built.ok());
  TissueModel m = std::move(built.value());
  REQUIRE(parameterize_3d_lsq(m, solid()).ok());
  const BccLatticeConstants k = bcc_lattice_constants(1.0e6, 0.02, false);
  // The central corner's springs: boundary influence decays but does not vanish at 3h from the
  // surface, so the tolerance is 5 % (measured: 2.8 % worst over the deep bulk).
  const Vec3 centre{0.06, 0.06, 0.06};
  int checked = 0;
  for (std::size_t s = 0; s < m.spring_nodes.size(); ++s) {
    const auto e = m.spring_nodes[s];
    if (norm(m.node_rest_pos[static_cast<std::size_t>(e.a)] - centre) > 1e-9 &&
        norm(m.node_rest_pos[static_cast<std::size_t>(e.b)] - centre) > 1e-9)
      continue;
    const double ref = std::abs(m.spring_rest_length[s] - 0.02) < 1e-9 ? k.k_axis : k.k_diag;
    CHECK(m.spring_stiffness[s] == Approx(ref).epsilon(0.05));
    ++checked;
  }
  CHECK(checked == 14);
}

TEST_CASE("3D dispatch errors and naive baseline", "[thesis3d]") {
  ChainDef chain;
  auto c = build_chain(chain);
  REQUIRE(c.ok());
  TissueModel m = std::move(c.value());
  CHECK_FALSE(parameterize_3d(m, solid(), Scheme::kWangCh7, {}).ok());
  // bcc-uniform on a cubic lattice is an error that names the scheme.
  CubicLatticeDef def;
  auto cube = build_cubic_lattice(def);
  REQUIRE(cube.ok());
  TissueModel lattice = std::move(cube.value());
  auto bad = parameterize_3d(lattice, solid(), Scheme::kBccUniform, {});
  REQUIRE_FALSE(bad.ok());
  CHECK(bad.error().message().find("bcc-uniform") != std::string::npos);
  // Naive: one k, and 2 k sum U^2 = 12 E V (the stiffness condition in aggregate).
  auto rep = parameterize_3d(lattice, solid(), Scheme::kNaive, {});
  REQUIRE(rep.ok());
  const double k0 = lattice.spring_stiffness.front();
  double sum_u2 = 0.0;
  for (std::size_t s = 0; s < lattice.spring_nodes.size(); ++s) {
    CHECK(lattice.spring_stiffness[s] == k0);
    sum_u2 += lattice.spring_rest_length[s] * lattice.spring_rest_length[s];
  }
  const double V = std::pow(0.01 * 3, 3);  // 4^3 nodes at 0.01 m
  CHECK(2.0 * k0 * sum_u2 == Approx(12.0 * 1.0e6 * V).epsilon(1e-12));
}
