// Validation cases for Wang (2005) Sec. 7.4 and the unstructured tet solve of Sec. 7.2:
// `cube-stretch` (Sec. 7.4.1), `shaft-stretch` and `shaft-torsion` (Sec. 7.4.2), `tet-isotropy`
// (how well the least-squares solve meets the isotropy conditions, and where it falls off) and
// `tet-lsq-timing` (slow: the solve on ~10k-node meshes).
//
// Young's modulus: the text states E = 10 N/cm^2 for the cube but its references (7.74)
// F = 1000 dL and (7.75) F = 523.6 dL (N, cm) both imply E = 100 N/cm^2. We use
// E = 100 N/cm^2 = 1e6 Pa so that the printed reference lines are reproduced: cube
// EA/L = 1e5 N/m (1000 N/cm), shaft pi E R^2 / L = 5.236e4 N/m (523.6 N/cm).
// nu = 1/4 for the reference solid: the only nu a spring network has (G = E / 2.5).
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "trocar/bench/thesis3d.h"
#include "trocar/bench/validation.h"
#include "trocar/mesh_builders.h"
#include "trocar/param_3d.h"
#include "trocar/parameterize.h"

namespace trocar::bench {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kE = 1.0e6;  // Pa (= 100 N/cm^2, see above)

Material ch7_material() {
  Material m;
  m.name = "ch7-solid";
  m.young_modulus = kE;
  m.poisson_ratio = 0.25;
  m.density = 1000.0;
  return m;
}

std::string fmt(const char* f, double v) {
  char buf[96];
  std::snprintf(buf, sizeof buf, f, v);
  return buf;
}

double mesh_volume(const TissueModel& m) {
  auto v = node_volumes_3d(m);
  double s = 0.0;
  if (v)
    for (double x : v.value()) s += x;
  return s;
}

// Cube of Sec. 7.4.1: 0.1 m, stretched and compressed by 0.5 % along x, y and z.
void stretch_rows(std::vector<ValidationRow>& out, const std::string& scheme,
                  const std::string& mesh, const TissueModel& model, double tol_force,
                  double tol_nu, bool checked) {
  const char* axes[3] = {"x", "y", "z"};
  const double L = 0.1, A = 0.01;
  for (int axis = 0; axis < 3; ++axis) {
    for (double strain : {0.005, -0.005}) {
      const double F = kE * A * strain;
      const thesis3d::StretchResult r = thesis3d::stretch_static(model, axis, F);
      const std::string dir = std::string(strain > 0 ? "stretch " : "compress ") + axes[axis];
      out.push_back(make_row("cube-stretch", scheme, mesh + " " + dir + " F/dL N/m",
                             r.ok ? r.stiffness : NAN, kE * A / L, tol_force, checked,
                             "ref EA/L (7.74)"));
      if (strain > 0) {
        const int l0 = axis == 0 ? 1 : 0, l1 = axis == 2 ? 1 : 2;
        out.push_back(make_row("cube-stretch", scheme,
                               mesh + " " + dir + " nu_" + axes[l0] + axes[axis],
                               r.ok ? r.nu_lateral[0] : NAN, 0.25, tol_nu, checked));
        out.push_back(make_row("cube-stretch", scheme,
                               mesh + " " + dir + " nu_" + axes[l1] + axes[axis],
                               r.ok ? r.nu_lateral[1] : NAN, 0.25, tol_nu, checked));
      }
    }
  }
}

void run_cube_stretch(std::vector<ValidationRow>& out) {
  const Material mat = ch7_material();
  // Structured: 10 x 10 x 10 cells of 1 cm, (7.71) topology (no body diagonals), corrected.
  CubicLatticeDef def;
  def.nx = def.ny = def.nz = 11;
  def.spacing = 0.01;
  def.body_diagonals = false;
  for (Scheme scheme : {Scheme::kWangCh7, Scheme::kNaive}) {
    auto built = build_cubic_lattice(def);
    if (!built) {
      out.push_back(make_row("cube-stretch", scheme_name(scheme), "cubic lattice", NAN, 1, 0.01,
                             true, built.error().message()));
      break;
    }
    TissueModel model = std::move(built.value());
    if (auto rep = parameterize(model, mat, scheme); !rep) {
      out.push_back(make_row("cube-stretch", scheme_name(scheme), "cubic lattice", NAN, 1, 0.01,
                             true, rep.error().message()));
      continue;
    }
    const bool wang = scheme == Scheme::kWangCh7;
    stretch_rows(out, scheme_name(scheme), "lattice 10^3", model, 0.02, 0.02, wang);
  }
  // Unstructured: the Gmsh tet cubes (assets/meshes/cube_10.msh and, twice as fine,
  // cube_10_fine.msh), least squares; the two sizes show whether the error is discretisation.
  for (const char* asset : {"assets/meshes/cube_10.msh", "assets/meshes/cube_10_fine.msh"}) {
    auto tets = thesis3d::load_asset_tets(asset);
    if (!tets) {
      out.push_back(make_row("cube-stretch", "wang-ch7", "tet cube", NAN, 1, 0.1, true,
                             tets.error().message()));
      return;
    }
    for (Scheme scheme : {Scheme::kWangCh7, Scheme::kNaive}) {
      TissueModel model = tets.value();
      if (auto rep = parameterize(model, mat, scheme); !rep) {
        out.push_back(make_row("cube-stretch", scheme_name(scheme), "tet cube", NAN, 1, 0.1, true,
                               rep.error().message()));
        continue;
      }
      // The text: tensile resistance "very close", Poisson effect "not accurately achieved ... not
      // even the same in two lateral directions"; it gives no numbers. Reported, not checked: the
      // coarse unstructured mesh is a documented limit (docs/thesis-validation.md, 3D section).
      const std::string mesh = "tets " + std::to_string(model.node_count()) + "n";
      stretch_rows(out, scheme_name(scheme), mesh, model, 0.10, 0.0, false);
    }
  }
}

void run_shaft_stretch(std::vector<ValidationRow>& out) {
  const Material mat = ch7_material();
  const double R = 0.05, L = 0.15;
  auto tets = thesis3d::load_asset_tets("assets/meshes/shaft_r5_l15.msh");
  if (!tets) {
    out.push_back(
        make_row("shaft-stretch", "wang-ch7", "load", NAN, 1, 0.1, true, tets.error().message()));
    return;
  }
  const double vol_ratio = mesh_volume(tets.value()) / (kPi * R * R * L);
  for (Scheme scheme : {Scheme::kWangCh7, Scheme::kNaive}) {
    TissueModel model = tets.value();
    if (auto rep = parameterize(model, mat, scheme); !rep) {
      out.push_back(make_row("shaft-stretch", scheme_name(scheme), "parameterize", NAN, 1, 0.1,
                             true, rep.error().message()));
      continue;
    }
    // Checked at 10 % (docs/thesis-ch6-ch7.md B3 proposal; the text says "very close").
    const bool wang = scheme == Scheme::kWangCh7;
    const std::string mesh = "tets " + std::to_string(model.node_count()) + "n";
    for (double strain : {0.005, -0.005}) {
      const double F = kE * kPi * R * R * strain;
      const thesis3d::StretchResult r = thesis3d::stretch_static(model, 2, F);
      const std::string dir = strain > 0 ? "stretch" : "compress";
      out.push_back(
          make_row("shaft-stretch", scheme_name(scheme), mesh + " " + dir + " F/dL N/m",
                   r.ok ? r.stiffness : NAN, kE * kPi * R * R / L, 0.10, wang,
                   "ref pi E R^2/L (7.75); mesh/cylinder volume " + fmt("%.4f", vol_ratio)));
      if (strain > 0) {
        out.push_back(make_row("shaft-stretch", scheme_name(scheme), mesh + " nu_xz",
                               r.ok ? r.nu_lateral[0] : NAN, 0.25, 0.0, false));
        out.push_back(make_row("shaft-stretch", scheme_name(scheme), mesh + " nu_yz",
                               r.ok ? r.nu_lateral[1] : NAN, 0.25, 0.0, false));
      }
    }
  }
}

void run_shaft_torsion(std::vector<ValidationRow>& out) {
  const Material mat = ch7_material();
  const double R = 0.05;
  auto tets = thesis3d::load_asset_tets("assets/meshes/shaft_r5_l15.msh");
  if (!tets) {
    out.push_back(
        make_row("shaft-torsion", "wang-ch7", "load", NAN, 1, 0.1, true, tets.error().message()));
    return;
  }
  const double G = kE / (2.0 * (1.0 + 0.25));
  const double J = kPi * R * R * R * R / 2.0;
  for (Scheme scheme : {Scheme::kWangCh7, Scheme::kNaive}) {
    TissueModel model = tets.value();
    if (auto rep = parameterize(model, mat, scheme); !rep) {
      out.push_back(make_row("shaft-torsion", scheme_name(scheme), "parameterize", NAN, 1, 0.1,
                             true, rep.error().message()));
      continue;
    }
    const bool wang = scheme == Scheme::kWangCh7;  // checked at 10 %, as the stretch
    const std::string mesh = "tets " + std::to_string(model.node_count()) + "n";
    for (double angle : {0.01, 0.05}) {
      const thesis3d::TorsionResult r = thesis3d::torsion_static(model, angle);
      out.push_back(make_row("shaft-torsion", scheme_name(scheme),
                             mesh + " M/alpha N*m^2 at " + fmt("%.2f", angle) + " rad",
                             r.ok ? r.torque / r.twist_rate : NAN, G * J, 0.10, wang,
                             "ref G J (7.76), G = E/2.5, J = pi R^4/2"));
    }
  }
}

// Isotropy residual by graph distance from the surface: ring 0 = surface nodes, ring 1 = their
// neighbours, ring >= 2 = "deep" nodes whose whole star is inside.
struct ResidualStats {
  double ring_mean[3] = {0, 0, 0};
  int ring_count[3] = {0, 0, 0};
  double deep_max = 0.0, stiffness_max = 0.0, k_min = 0.0;
};
ResidualStats residual_stats(const TissueModel& model) {
  ResidualStats st;
  auto vol = node_volumes_3d(model);
  if (!vol) return st;
  const Isotropy3dResidual r = isotropy_residual_3d(model, kE, vol.value());
  std::vector<int> ring(r.isotropy.size(), 2);
  for (std::size_t m = 0; m < ring.size(); ++m)
    if (r.boundary[m]) ring[m] = 0;
  for (const auto& e : model.spring_nodes) {
    const auto a = static_cast<std::size_t>(e.a), b = static_cast<std::size_t>(e.b);
    if (ring[a] == 0 && ring[b] == 2) ring[b] = 1;
    if (ring[b] == 0 && ring[a] == 2) ring[a] = 1;
  }
  for (std::size_t m = 0; m < r.isotropy.size(); ++m) {
    st.stiffness_max = std::max(st.stiffness_max, std::abs(r.stiffness[m]));
    st.ring_mean[ring[m]] += r.isotropy[m];
    ++st.ring_count[ring[m]];
    if (ring[m] == 2) st.deep_max = std::max(st.deep_max, r.isotropy[m]);
  }
  for (int i = 0; i < 3; ++i)
    if (st.ring_count[i]) st.ring_mean[i] /= st.ring_count[i];
  st.k_min = *std::min_element(model.spring_stiffness.begin(), model.spring_stiffness.end());
  return st;
}

// Solves `model` in place and appends its residual rows; `box`: also a linear uniaxial test along x
// (affine-vs-relaxed response: the Ch. 7 conditions are affine, the network relaxes).
void isotropy_rows(std::vector<ValidationRow>& out, const std::string& mesh, TissueModel& model,
                   bool force_lsq, bool box) {
  const Material mat = ch7_material();
  auto rep =
      force_lsq ? parameterize_3d_lsq(model, mat) : parameterize(model, mat, Scheme::kWangCh7);
  if (!rep) {
    out.push_back(
        make_row("tet-isotropy", "wang-ch7", mesh, NAN, 0, 1e-9, true, rep.error().message()));
    return;
  }
  const ResidualStats st = residual_stats(model);
  const std::string note = fmt("solve %.3f s", rep->solve_seconds);
  out.push_back(make_row("tet-isotropy", "wang-ch7", mesh + " max |stiffness residual| (7.59)",
                         st.stiffness_max, 0.0, 1e-9, true, "hard condition"));
  out.push_back(make_row("tet-isotropy", "wang-ch7", mesh + " min k N/m (k >= 0)",
                         std::min(0.0, st.k_min), 0.0, 0.0, true, fmt("min k = %.4g", st.k_min)));
  const auto zeros = std::count_if(model.spring_stiffness.begin(), model.spring_stiffness.end(),
                                   [](double k) { return k == 0.0; });
  out.push_back(make_row("tet-isotropy", "wang-ch7",
                         mesh + " springs at the bound k = 0 (fraction)",
                         static_cast<double>(zeros) / model.spring_count(), 0.0, 0.0, false,
                         std::to_string(zeros) + " of " + std::to_string(model.spring_count())));
  const char* ring_name[3] = {" surface", " ring 1", " deep (ring >= 2)"};
  for (int i = 2; i >= 0; --i) {
    if (st.ring_count[i] == 0) continue;
    out.push_back(
        make_row("tet-isotropy", "wang-ch7", mesh + ring_name[i] + " mean isotropy residual",
                 st.ring_mean[i], 0.0, 0.0, false,
                 std::to_string(st.ring_count[i]) + " nodes" + (i == 2 ? "; " + note : "")));
  }
  out.push_back(make_row("tet-isotropy", "wang-ch7", mesh + " deep max isotropy residual",
                         st.deep_max, 0.0, 0.0, false));
  if (box) {
    const thesis3d::UniaxialResult u = thesis3d::uniaxial_linear(model, 0, 1e-3);
    out.push_back(make_row("tet-isotropy", "wang-ch7", mesh + " block E_eff/E along x",
                           u.ok ? u.young / kE : NAN, 1.0, 0.0, false,
                           "linear, free lateral faces"));
    out.push_back(make_row("tet-isotropy", "wang-ch7", mesh + " block nu_yx",
                           u.ok ? u.nu_lateral[0] : NAN, 0.25, 0.0, false));
    out.push_back(make_row("tet-isotropy", "wang-ch7", mesh + " block nu_zx",
                           u.ok ? u.nu_lateral[1] : NAN, 0.25, 0.0, false));
  }
}

void run_tet_isotropy(std::vector<ValidationRow>& out) {
  // The residual is ||sum w e^(x4) - (sum w / 15) sym(dd)||_F / (12 E V_m), dimensionless; for
  // scale: a node star with all its stiffness in one direction scores 0.76, uniform k on a
  // jittered BCC star about 0.05.
  {
    // BCC solved as if unstructured: the solver must find the exact interior assignment.
    BccLatticeDef def;
    def.nx = def.ny = def.nz = 7;
    def.spacing = 0.02;
    auto built = build_bcc_lattice(def);
    if (built) {
      TissueModel model = std::move(built.value());
      TissueModel solved_copy = model;
      isotropy_rows(out, "bcc 7^3 (solver)", solved_copy, true, true);
      TissueModel solved = model;
      if (parameterize_3d_lsq(solved, ch7_material())) {
        // Deep-interior springs (both ends at least 2h from the surface) vs the closed form.
        Vec3 lo, hi;
        thesis3d::bounds(solved, &lo, &hi);
        const BccLatticeConstants k = bcc_lattice_constants(kE, 0.02, false);
        double worst = 0.0;
        for (std::size_t s = 0; s < solved.spring_nodes.size(); ++s) {
          bool deep = true;
          for (std::int32_t nd : {solved.spring_nodes[s].a, solved.spring_nodes[s].b}) {
            const Vec3& p = solved.node_rest_pos[static_cast<std::size_t>(nd)];
            for (int a = 0; a < 3; ++a)
              deep = deep && p[a] - lo[a] >= 0.04 - 1e-9 && hi[a] - p[a] >= 0.04 - 1e-9;
          }
          if (!deep) continue;
          const double ref =
              std::abs(solved.spring_rest_length[s] - 0.02) < 1e-9 ? k.k_axis : k.k_diag;
          worst = std::max(worst, std::abs(solved.spring_stiffness[s] - ref) / ref);
        }
        out.push_back(make_row("tet-isotropy", "wang-ch7",
                               "bcc 7^3 (solver) deep-interior k vs 2Eh/5, 3Eh/5", worst, 0.0, 0.05,
                               true, "max relative deviation"));
      }
    }
  }
  for (double jitter : {0.01, 0.05, 0.1, 0.2}) {
    auto mesh = thesis3d::jittered_bcc(7, 0.02, jitter, 7u);
    if (!mesh) {
      out.push_back(make_row("tet-isotropy", "wang-ch7", "jittered bcc", NAN, 0, 0, false,
                             mesh.error().message()));
      continue;
    }
    isotropy_rows(out, "bcc 7^3 jitter " + fmt("%.2f", jitter) + "h", mesh.value(), false, true);
  }
  for (const char* asset : {"assets/meshes/cube_10.msh", "assets/meshes/shaft_r5_l15.msh"}) {
    auto mesh = thesis3d::load_asset_tets(asset);
    if (!mesh) {
      out.push_back(
          make_row("tet-isotropy", "wang-ch7", asset, NAN, 0, 0, true, mesh.error().message()));
      continue;
    }
    const std::string name = std::string(asset).substr(std::string(asset).rfind('/') + 1) + " " +
                             std::to_string(mesh->node_count()) + "n";
    isotropy_rows(out, name, mesh.value(), false, name.rfind("cube", 0) == 0);
  }
  // Baseline for scale: uniform k on the Gmsh cube.
  if (auto mesh = thesis3d::load_asset_tets("assets/meshes/cube_10.msh"); mesh) {
    TissueModel model = std::move(mesh.value());
    if (parameterize(model, ch7_material(), Scheme::kNaive)) {
      const ResidualStats st = residual_stats(model);
      out.push_back(make_row("tet-isotropy", "naive", "cube_10.msh ring 1 mean isotropy residual",
                             st.ring_mean[1], 0.0, 0.0, false));
      out.push_back(make_row("tet-isotropy", "naive", "cube_10.msh max |stiffness residual| (7.59)",
                             st.stiffness_max, 0.0, 0.0, false));
    }
  }
}

void run_tet_lsq_timing(std::vector<ValidationRow>& out) {
  // ~10k nodes: BCC 17^3 corners + 16^3 centres = 9009 nodes, jittered by 0.1 h.
  for (int n : {9, 13, 17}) {
    auto mesh = thesis3d::jittered_bcc(n, 0.01, 0.1, 11u);
    if (!mesh) continue;
    TissueModel model = std::move(mesh.value());
    const auto t0 = std::chrono::steady_clock::now();
    auto rep = parameterize(model, ch7_material(), Scheme::kWangCh7);
    const double sec = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    const std::string label = std::to_string(model.node_count()) + " nodes, " +
                              std::to_string(model.spring_count()) + " springs";
    out.push_back(make_row(
        "tet-lsq-timing", "wang-ch7", label + " solve s", rep ? sec : NAN, 0.0, 0.0, false,
        rep ? std::to_string(rep->iterations) + " active-set iterations" : rep.error().message()));
  }
}

const ValidationCaseRegistration reg_cube_stretch{
    {"cube-stretch",
     "Sec. 7.4.1: 0.1 m cube, stretch and compress 0.5% along x, y, z (solve_static): F/dL vs "
     "EA/L and both lateral strains vs nu = 1/4; cubic lattice and Gmsh tets",
     &run_cube_stretch, true}};
const ValidationCaseRegistration reg_shaft_stretch{
    {"shaft-stretch",
     "Sec. 7.4.2: shaft R = 0.05 m, L = 0.15 m, Gmsh tets, axial stretch/compression: F/dL vs "
     "pi E R^2/L, lateral strains reported",
     &run_shaft_stretch, true}};
const ValidationCaseRegistration reg_shaft_torsion{
    {"shaft-torsion",
     "Sec. 7.4.2: shaft R = 0.05 m, L = 0.15 m, one end clamped, other end twisted: M/alpha vs G J",
     &run_shaft_torsion, true}};
const ValidationCaseRegistration reg_tet_isotropy{
    {"tet-isotropy",
     "Sec. 7.2 least squares on tet meshes: hard stiffness condition, k >= 0, isotropy residual "
     "on BCC (exact), jittered BCC and Gmsh meshes",
     &run_tet_isotropy, false}};
const ValidationCaseRegistration reg_tet_lsq_timing{
    {"tet-lsq-timing", "Sec. 7.2 least-squares solve time on jittered BCC meshes up to 9009 nodes",
     &run_tet_lsq_timing, true}};

}  // namespace
}  // namespace trocar::bench
