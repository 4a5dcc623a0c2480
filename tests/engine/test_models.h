// Small models shared by the engine tests, built with the public mesh builders and filled with
// uniform constants (the tests here check the integrators, not a parameterization).
#pragma once

#include <catch2/catch.hpp>

#include "trocar/mesh_builders.h"
#include "trocar/step.h"

namespace trocar::test {

/// A single oscillator: node 0 pinned at the origin, node 1 of mass m at (L, 0, 0), spring k.
inline TissueModel oscillator(double m, double k, double L = 0.1, double node_damping = 0.0) {
  TissueModel model;
  model.name = "oscillator";
  model.add_node({0, 0, 0}, m, NodeKind::kPinned);
  model.add_node({L, 0, 0}, m, NodeKind::kFree, node_damping);
  model.add_spring(0, 1, k);
  return model;
}

/// A cubic lattice with uniform node mass `m` and spring constant `k`; nodes on the x = 0 face
/// pinned when `pin_left`.
inline TissueModel uniform_lattice(int nx, int ny, int nz, double spacing, double m, double k,
                                   bool pin_left = true, double spring_damping = 0.0) {
  CubicLatticeDef def;
  def.nx = nx;
  def.ny = ny;
  def.nz = nz;
  def.spacing = spacing;
  auto built = build_cubic_lattice(def);
  REQUIRE(built.ok());
  TissueModel model = std::move(built.value());
  model.name = "lattice";
  for (std::size_t i = 0; i < model.node_rest_pos.size(); ++i) {
    model.node_mass[i] = m;
    if (pin_left && model.node_rest_pos[i].x < 1e-12) model.node_kind[i] = NodeKind::kPinned;
  }
  for (std::size_t e = 0; e < model.spring_nodes.size(); ++e) {
    model.spring_stiffness[e] = k;
    model.spring_damping[e] = spring_damping;
  }
  return model;
}

}  // namespace trocar::test
