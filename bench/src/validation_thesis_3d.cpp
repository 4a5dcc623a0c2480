// Validation cases for Wang (2005) Ch. 7 on structured lattices: `cube-structured` (the cubic
// lattice closed forms and the (7.70) erratum) and `cube-bcc` (the BCC uniform assignment).
// Linear (small-displacement) static tests with roller conditions; see thesis3d_support.h.
#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "trocar/bench/thesis3d.h"
#include "trocar/bench/validation.h"
#include "trocar/mesh_builders.h"
#include "trocar/param_3d.h"
#include "trocar/parameterize.h"

namespace trocar::bench {
namespace {

using thesis3d::uniaxial_linear;

// The 4 x 4 x 4-cell block of docs/thesis-ch6-ch7.md T9: edge 0.1 m, h = 0.025 m,
// E = 1 MPa (= 100 N/cm^2), nu = 1/4 (the only nu a spring network has).
Material block_material() {
  Material m;
  m.name = "ch7-block";
  m.young_modulus = 1.0e6;
  m.poisson_ratio = 0.25;
  m.density = 1000.0;
  return m;
}

constexpr double kStrain = 1e-3;

void add_uniaxial_rows(std::vector<ValidationRow>& out, const char* case_name,
                       const std::string& scheme, const std::string& variant,
                       const TissueModel& model, double E, double young_ref, double tol,
                       bool checked) {
  const char* axes[3] = {"x", "y", "z"};
  for (int axis = 0; axis < 3; ++axis) {
    const thesis3d::UniaxialResult r = uniaxial_linear(model, axis, kStrain);
    const std::string a = axes[axis];
    const int l0 = axis == 0 ? 1 : 0, l1 = axis == 2 ? 1 : 2;
    out.push_back(make_row(case_name, scheme, variant + " E_eff/E along " + a,
                           r.ok ? r.young / E : NAN, young_ref, tol, checked));
    out.push_back(make_row(case_name, scheme, variant + " nu_" + axes[l0] + a,
                           r.ok ? r.nu_lateral[0] : NAN, 0.25, tol, checked));
    out.push_back(make_row(case_name, scheme, variant + " nu_" + axes[l1] + a,
                           r.ok ? r.nu_lateral[1] : NAN, 0.25, tol, checked));
  }
}

void run_cube_structured(std::vector<ValidationRow>& out) {
  const Material mat = block_material();
  struct Variant {
    const char* label;
    bool face, body;
  };
  const Variant variants[] = {
      {"(7.71) k3=0", true, false},
      {"(7.72-73) k2=0", false, true},
      {"all three types", true, true},
  };
  for (const Variant& v : variants) {
    for (Scheme scheme : {Scheme::kWangCh7, Scheme::kWangCh7Printed}) {
      CubicLatticeDef def;
      def.nx = def.ny = def.nz = 5;
      def.spacing = 0.025;
      def.face_diagonals = v.face;
      def.body_diagonals = v.body;
      auto built = build_cubic_lattice(def);
      if (!built) {
        out.push_back(make_row("cube-structured", scheme_name(scheme), v.label, NAN, 1.0, 1e-6,
                               true, built.error().message()));
        continue;
      }
      TissueModel model = std::move(built.value());
      auto rep = parameterize(model, mat, scheme);
      if (!rep) {
        out.push_back(make_row("cube-structured", scheme_name(scheme), v.label, NAN, 1.0, 1e-6,
                               true, rep.error().message()));
        continue;
      }
      const bool printed = scheme == Scheme::kWangCh7Printed;
      // Printed (7.70) is twice too stiff: E_eff/E = 2 exactly (erratum row, checked as such).
      add_uniaxial_rows(out, "cube-structured", scheme_name(scheme), v.label, model,
                        mat.young_modulus, printed ? 2.0 : 1.0, 1e-6, true);
    }
  }
  // Baseline: uniform k, no preload (not isotropic: reported, not checked).
  CubicLatticeDef def;
  def.nx = def.ny = def.nz = 5;
  def.spacing = 0.025;
  auto built = build_cubic_lattice(def);
  if (built) {
    TissueModel model = std::move(built.value());
    if (auto rep = parameterize(model, mat, Scheme::kNaive); rep) {
      const thesis3d::UniaxialResult r = uniaxial_linear(model, 0, kStrain);
      out.push_back(make_row("cube-structured", "naive", "all three types E_eff/E along x",
                             r.ok ? r.young / mat.young_modulus : NAN, 1.0, 0.0, false));
      out.push_back(make_row("cube-structured", "naive", "all three types nu_yx",
                             r.ok ? r.nu_lateral[0] : NAN, 0.25, 0.0, false));
    }
  }
}

void run_cube_bcc(std::vector<ValidationRow>& out) {
  const Material mat = block_material();
  BccLatticeDef def;
  def.nx = def.ny = def.nz = 5;
  def.spacing = 0.025;
  for (Scheme scheme : {Scheme::kBccUniform, Scheme::kWangCh7}) {
    auto built = build_bcc_lattice(def);
    if (!built) {
      out.push_back(make_row("cube-bcc", scheme_name(scheme), "build", NAN, 0.0, 1e-12, true,
                             built.error().message()));
      return;
    }
    TissueModel model = std::move(built.value());
    auto rep = parameterize(model, mat, scheme);
    if (!rep) {
      out.push_back(make_row("cube-bcc", scheme_name(scheme), "parameterize", NAN, 0.0, 1e-12,
                             true, rep.error().message()));
      continue;
    }
    auto vol = node_volumes_3d(model);
    const Isotropy3dResidual res = isotropy_residual_3d(model, mat.young_modulus, vol.value());
    // "Complete" nodes have the full BCC star: not on the surface and 14 springs (6 axis, 8
    // diagonal). Centres of boundary cells are inside but miss their outer axis neighbour.
    std::vector<int> degree(model.node_rest_pos.size(), 0);
    for (const auto& e : model.spring_nodes) {
      ++degree[static_cast<std::size_t>(e.a)];
      ++degree[static_cast<std::size_t>(e.b)];
    }
    double iso_int = 0.0, stiff_int = 0.0, iso_bnd = 0.0, iso_inc = 0.0;
    std::int32_t probe = -1;
    Vec3 lo, hi;
    thesis3d::bounds(model, &lo, &hi);
    const Vec3 mid = (lo + hi) * 0.5;
    double best = 1e300;
    for (std::size_t m = 0; m < res.isotropy.size(); ++m) {
      if (res.boundary[m]) {
        iso_bnd = std::max(iso_bnd, res.isotropy[m]);
        continue;
      }
      if (degree[m] != 14) {
        iso_inc = std::max(iso_inc, res.isotropy[m]);
        continue;
      }
      iso_int = std::max(iso_int, res.isotropy[m]);
      stiff_int = std::max(stiff_int, std::abs(res.stiffness[m]));
      const double d = norm(model.node_rest_pos[m] - mid);
      if (d < best) { best = d; probe = static_cast<std::int32_t>(m); }
    }
    const std::string s = scheme_name(scheme);
    out.push_back(make_row("cube-bcc", s, "max isotropy residual, complete-star nodes", iso_int, 0.0, 1e-12));
    out.push_back(make_row("cube-bcc", s, "max stiffness residual (7.59), complete-star nodes", stiff_int, 0.0,
                           1e-12));
    out.push_back(make_row("cube-bcc", s, "max isotropy residual, boundary-cell centres",
                           iso_inc, 0.0, 0.0, false, "inside, star cut by the boundary"));
    out.push_back(make_row("cube-bcc", s, "max isotropy residual, surface nodes", iso_bnd, 0.0,
                           0.0, false, "reported only"));
    if (probe >= 0) {
      const NodeElasticity el =
          node_elasticity_3d(model, probe, vol.value()[static_cast<std::size_t>(probe)]);
      out.push_back(make_row("cube-bcc", s, "interior node homogenized E_x/E",
                             el.young_x / mat.young_modulus, 1.0, 1e-9));
      out.push_back(make_row("cube-bcc", s, "interior node homogenized nu_yx", el.nu_yx, 0.25, 1e-9));
      out.push_back(make_row("cube-bcc", s, "interior node homogenized nu_zx", el.nu_zx, 0.25, 1e-9));
    }
    if (scheme == Scheme::kBccUniform) {
      // Finite 4x4x4-cell block: the boundary layer makes it differ from the bulk (reported).
      add_uniaxial_rows(out, "cube-bcc", s, "block", model, mat.young_modulus, 1.0, 0.0, false);
    }
  }
}

const ValidationCaseRegistration reg_cube_structured{
    {"cube-structured",
     "Ch. 7 cubic lattice 4x4x4 cells, closed forms (7.69)-(7.73): E_eff/E and nu by a static "
     "uniaxial test; corrected (7.70) gives 1 and 1/4, printed gives 2 (erratum)",
     &run_cube_structured, false}};
const ValidationCaseRegistration reg_cube_bcc{
    {"cube-bcc",
     "BCC tet lattice, uniform assignment k_axis = 2Eh/5, k_diag = 3Eh/5: zero interior residual, "
     "homogenized E and nu = 1/4, finite-block response",
     &run_cube_bcc, false}};

}  // namespace
}  // namespace trocar::bench
