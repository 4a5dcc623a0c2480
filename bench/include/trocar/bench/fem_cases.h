// FEM reference set-ups shared by the FEM tests and `trocar bench fem-convergence`: structured
// meshes, loads, and the analytic answers (Timoshenko cantilever, Saint-Venant torsion).
#pragma once

#include <cmath>
#include <vector>

#include "trocar/fem.h"

namespace trocar::bench::fem_cases {

inline trocar::Material material(double E, double nu, double rho = 1000.0) {
  trocar::Material m;
  m.name = "test";
  m.young_modulus = E;
  m.poisson_ratio = nu;
  m.density = rho;
  return m;
}

/// Nodes of `mesh` with coordinate `axis` equal to `value` (within 1e-9 relative).
inline std::vector<std::int32_t> nodes_on(const trocar::TetMesh& mesh, int axis, double value) {
  std::vector<std::int32_t> out;
  for (std::size_t i = 0; i < mesh.nodes.size(); ++i) {
    if (std::abs(mesh.nodes[i][axis] - value) <= 1e-9 * (1.0 + std::abs(value))) {
      out.push_back(static_cast<std::int32_t>(i));
    }
  }
  return out;
}

/// Boundary faces of `model` whose three nodes all lie on the plane coordinate[axis] == value.
inline std::vector<trocar::Triangle> faces_on(const trocar::FemModel& model, int axis, double value) {
  std::vector<trocar::Triangle> out;
  for (const trocar::Triangle& t : model.surface_triangles) {
    bool on = true;
    for (int k = 0; k < 3; ++k) {
      on = on && std::abs(model.node_rest_pos[t.v[k]][axis] - value) <= 1e-9 * (1.0 + std::abs(value));
    }
    if (on) out.push_back(t);
  }
  return out;
}

/// Cantilever along x (length L, width b along y, height h along z), clamped at x = 0, total shear
/// force F along -z spread as a uniform traction over the end face x = L. Returns the mean z
/// displacement of the end-face nodes (m, negative = down).
inline double cantilever_tip(double L, double b, double h, int nx, int ny, int nz, double E,
                             double nu, double F, trocar::FemFormulation f);

/// Nodes of `model` (corners and, for T10, mid-edge nodes) with coordinate `axis` equal to `value`.
inline std::vector<std::int32_t> model_nodes_on(const trocar::FemModel& model, int axis,
                                                double value) {
  std::vector<std::int32_t> out;
  for (std::size_t i = 0; i < model.node_rest_pos.size(); ++i) {
    if (std::abs(model.node_rest_pos[i][axis] - value) <= 1e-9 * (1.0 + std::abs(value))) {
      out.push_back(static_cast<std::int32_t>(i));
    }
  }
  return out;
}

/// Work-conjugate displacement of a load: sum_i f_i . u_i / |sum_i f_i| (m). For a uniform end
/// traction it is the area-weighted mean deflection of the loaded face, the quantity whose error
/// is the compliance (energy) error and so converges at the energy rate.
inline double work_conjugate(const std::vector<trocar::Vec3>& f,
                             const std::vector<trocar::Vec3>& pos,
                             const std::vector<trocar::Vec3>& rest) {
  double work = 0.0;
  trocar::Vec3 total;
  for (std::size_t i = 0; i < f.size(); ++i) {
    work += trocar::dot(f[i], pos[i] - rest[i]);
    total += f[i];
  }
  return work / trocar::norm(total);
}

struct CantileverResult {
  double mean_node_w = 0.0;  // mean z displacement of the corner nodes of the end face, m
  double work_w = 0.0;       // work-conjugate end deflection (see work_conjugate), m
  std::int32_t nodes = 0;
};

/// Cantilever of either element order (T10: mid-edge nodes of the clamp are clamped too);
/// deflections are returned positive downwards.
inline CantileverResult cantilever_run(double L, double b, double h, int nx, int ny, int nz,
                                       double E, double nu, double F, trocar::FemFormulation f,
                                       trocar::FemElementOrder order) {
  const trocar::TetMesh mesh = trocar::build_box_tets(L, b, h, nx, ny, nz);
  auto model = order == trocar::FemElementOrder::kQuadratic
                   ? trocar::build_fem_model_quadratic(mesh.nodes, mesh.tets, material(E, nu),
                                                       nodes_on(mesh, 0, 0.0), "cantilever")
                   : trocar::build_fem_model(mesh.nodes, mesh.tets, material(E, nu),
                                             nodes_on(mesh, 0, 0.0), "cantilever");
  CantileverResult r;
  if (!model) return {NAN, NAN, 0};
  trocar::FemLoads loads;
  for (const trocar::Triangle& t : faces_on(*model, 0, L)) {
    loads.tractions.push_back({t, trocar::Vec3(0.0, 0.0, -F / (b * h)), 0.0});
  }
  trocar::FemState s = trocar::make_fem_rest_state(*model);
  trocar::FemStaticSettings settings;
  settings.formulation = f;
  (void)trocar::fem_solve_static(*model, s, loads, settings);
  double sum = 0.0;
  const auto tip = nodes_on(mesh, 0, L);
  for (std::int32_t i : tip) sum += s.pos[i].z - mesh.nodes[i].z;
  r.mean_node_w = -sum / static_cast<double>(tip.size());
  r.work_w = work_conjugate(trocar::fem_load_vector(*model, loads), s.pos, model->node_rest_pos);
  r.nodes = model->node_count();
  return r;
}

inline double cantilever_tip(double L, double b, double h, int nx, int ny, int nz, double E,
                             double nu, double F, trocar::FemFormulation f) {
  return -cantilever_run(L, b, h, nx, ny, nz, E, nu, F, f, trocar::FemElementOrder::kLinear)
              .mean_node_w;
}

struct TorsionResult {
  double mean_node_twist =
      0.0;                  // mean small-angle twist of the end-face corner nodes at r > 0, rad
  double work_twist = 0.0;  // work-conjugate twist sum_i f_i . u_i / T, rad
  std::int32_t nodes = 0;
};

/// Shaft of radius R, length L along z (build_cylinder_tets(R, L, n_r, n_theta, n_z)), base z = 0
/// clamped, torque T on the end face as the Saint-Venant shear traction tau = T r / J, integrated
/// consistently over each face (fem_add_face_load). T10 with `curved`: the mid-edge nodes of
/// boundary edges on the mantle are moved radially onto the circle r = R (isoparametric curved
/// elements); otherwise the cross-section is the inscribed polygon.
inline TorsionResult torsion_run(double R, double L, int n_r, int n_theta, int n_z, double E,
                                 double nu, double T, trocar::FemFormulation f,
                                 trocar::FemElementOrder order, bool curved) {
  const double J = std::acos(-1.0) * R * R * R * R / 2.0;
  const trocar::TetMesh mesh = trocar::build_cylinder_tets(R, L, n_r, n_theta, n_z);
  trocar::FemQuadraticOptions opt;
  if (curved) {
    opt.place_boundary_midnode = [R](const trocar::Vec3& mid, const trocar::Vec3& a,
                                     const trocar::Vec3& b) {
      auto on_mantle = [R](const trocar::Vec3& p) {
        return std::abs(std::hypot(p.x, p.y) - R) < 1e-9 * R;
      };
      if (!on_mantle(a) || !on_mantle(b)) return mid;
      const double r = std::hypot(mid.x, mid.y);
      return trocar::Vec3(mid.x * R / r, mid.y * R / r, mid.z);
    };
  }
  auto model = order == trocar::FemElementOrder::kQuadratic
                   ? trocar::build_fem_model_quadratic(mesh.nodes, mesh.tets, material(E, nu),
                                                       nodes_on(mesh, 2, 0.0), "shaft", opt)
                   : trocar::build_fem_model(mesh.nodes, mesh.tets, material(E, nu),
                                             nodes_on(mesh, 2, 0.0), "shaft");
  if (!model) return {NAN, NAN, 0};
  std::vector<trocar::Vec3> load(model->node_rest_pos.size());
  for (const trocar::Triangle& t : faces_on(*model, 2, L)) {
    trocar::fem_add_face_load(
        *model, t,
        [T, J](const trocar::Vec3& x, const trocar::Vec3&) {
          return trocar::Vec3(-x.y, x.x, 0.0) * (T / J);
        },
        load);
  }
  trocar::FemState s = trocar::make_fem_rest_state(*model);
  s.external_force = load;
  trocar::FemStaticSettings settings;
  settings.formulation = f;
  (void)trocar::fem_solve_static(*model, s, {}, settings);
  TorsionResult r;
  double sum = 0.0;
  int count = 0;
  for (std::int32_t i : nodes_on(mesh, 2, L)) {
    const trocar::Vec3 X = mesh.nodes[i];
    const double r2 = X.x * X.x + X.y * X.y;
    if (r2 < 1e-12) continue;
    const trocar::Vec3 u = s.pos[i] - X;
    sum += (X.x * u.y - X.y * u.x) / r2;
    ++count;
  }
  r.mean_node_twist = sum / count;
  double work = 0.0;
  for (std::size_t i = 0; i < load.size(); ++i)
    work += trocar::dot(load[i], s.pos[i] - model->node_rest_pos[i]);
  r.work_twist = work / T;
  r.nodes = model->node_count();
  return r;
}

/// Timoshenko cantilever tip deflection magnitude (m): F L^3/(3 E I) + F L/(kappa G A),
/// kappa = 10(1+nu)/(12+11nu) (Cowper's value for a rectangle).
inline double timoshenko_tip(double L, double b, double h, double E, double nu, double F) {
  const double I = b * h * h * h / 12.0, A = b * h, G = E / (2.0 * (1.0 + nu));
  const double kappa = 10.0 * (1.0 + nu) / (12.0 + 11.0 * nu);
  return F * L * L * L / (3.0 * E * I) + F * L / (kappa * G * A);
}

}  // namespace trocar::bench::fem_cases
