// Shared set-ups of the FEM tests: structured meshes, loads, analytic answers.
#pragma once

#include <cmath>
#include <vector>

#include "trocar/fem.h"

namespace fem_test {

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
                             double nu, double F, trocar::FemFormulation f) {
  const trocar::TetMesh mesh = trocar::build_box_tets(L, b, h, nx, ny, nz);
  auto model = trocar::build_fem_model(mesh.nodes, mesh.tets, material(E, nu),
                                       nodes_on(mesh, 0, 0.0), "cantilever");
  if (!model) return NAN;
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
  return sum / static_cast<double>(tip.size());
}

/// Timoshenko cantilever tip deflection magnitude (m): F L^3/(3 E I) + F L/(kappa G A),
/// kappa = 10(1+nu)/(12+11nu) (Cowper's value for a rectangle).
inline double timoshenko_tip(double L, double b, double h, double E, double nu, double F) {
  const double I = b * h * h * h / 12.0, A = b * h, G = E / (2.0 * (1.0 + nu));
  const double kappa = 10.0 * (1.0 + nu) / (12.0 + 11.0 * nu);
  return F * L * L * L / (3.0 * E * I) + F * L / (kappa * G * A);
}

}  // namespace fem_test
