// Small scenes for the world tests, with spring constants and masses set directly (no
// parameterization) so the expected numbers are easy to derive.
#pragma once

#include <cmath>
#include <utility>

#include "trocar/mesh_builders.h"
#include "trocar/world.h"

namespace trocar::test {

/// Uniform k, node mass and node damping on a builder's model.
inline void set_uniform(TissueModel& m, double k, double mass, double node_damping,
                        double spring_damping = 0.0) {
  for (double& x : m.spring_stiffness) x = k;
  for (double& x : m.spring_damping) x = spring_damping;
  for (double& x : m.node_mass) x = mass;
  for (double& x : m.node_damping) x = node_damping;
}

/// A square sheet of n x n nodes, spacing h, centred on the origin at height z, edges pinned.
inline TissueModel pinned_sheet(int n, double h, double z, double k = 20.0, double mass = 2e-5) {
  GridDef g;
  g.nx = n;
  g.ny = n;
  g.dx = h;
  g.dy = h;
  TissueModel m = std::move(build_grid(g).value());
  set_uniform(m, k, mass, 40.0 * mass);
  const double half = 0.5 * (n - 1) * h;
  for (std::size_t i = 0; i < m.node_rest_pos.size(); ++i) {
    Vec3& p = m.node_rest_pos[i];
    p += Vec3{-half, -half, z};
    const bool edge = std::abs(std::abs(p.x) - half) < 1e-9 || std::abs(std::abs(p.y) - half) < 1e-9;
    if (edge) m.node_kind[i] = NodeKind::kPinned;
  }
  return m;
}

/// A block of nx x nx x nz nodes, spacing h, top face at z = top, bottom layer pinned.
inline TissueModel pinned_block(int nx, int nz, double h, double top, double k = 40.0,
                                double mass = 1e-3) {
  CubicLatticeDef c;
  c.nx = nx;
  c.ny = nx;
  c.nz = nz;
  c.spacing = h;
  TissueModel m = std::move(build_cubic_lattice(c).value());
  set_uniform(m, k, mass, 30.0 * mass);
  const double half = 0.5 * (nx - 1) * h;
  const double depth = (nz - 1) * h;
  for (std::size_t i = 0; i < m.node_rest_pos.size(); ++i) {
    Vec3& p = m.node_rest_pos[i];
    p += Vec3{-half, -half, top - depth};
    if (p.z < top - depth + 1e-9) m.node_kind[i] = NodeKind::kPinned;
  }
  return m;
}

inline TissueDef tissue_def(std::string name, TissueModel model, int substeps = 4) {
  TissueDef d;
  d.name = std::move(name);
  d.model = std::move(model);
  d.settings.integrator = Integrator::kSymplecticEuler;
  d.settings.substeps = substeps;
  return d;
}

/// A grasper pointing straight down from a port above the origin, tip at `tip`.
inline InstrumentDef vertical_grasper(const Vec3& tip, double port_height = 0.10) {
  InstrumentDef d;
  d.name = "grasper";
  d.port = Vec3{tip.x, tip.y, port_height};
  d.initial_tip = tip;
  return d;
}

inline World make_world(WorldDef def) {
  Result<World> r = create_world(std::move(def));
  if (!r.ok()) throw std::runtime_error(r.error().message());
  return std::move(r.value());
}

}  // namespace trocar::test
