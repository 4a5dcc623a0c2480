// Thin-plate reference: Kirchhoff plate bending with the Morley triangle.
//
// The Morley element is the simplest Kirchhoff plate triangle: quadratic deflection w per element,
// six degrees of freedom (w at the three corners, the normal slope dw/dn at the three edge
// midpoints), constant curvature. It is non-conforming but passes the patch test, so the
// deflection converges to the Kirchhoff solution as the mesh is refined (O(h^2) in w for smooth
// problems). It is the reference for the dissertation's §6.4.1 plate cases (ANSYS is not
// available): a plate clamped along one edge, a point load at a corner or a uniform pressure.
//
// Plate in the z = 0 plane; w is the deflection along +z (m). Bending stiffness
// D = E h^3 / (12 (1 - nu^2)) (N m) from Material young_modulus, poisson_ratio and thickness.
// Small deflection, no membrane action, no shear deformation (h << span).
#pragma once

#include <cstdint>
#include <vector>

#include "trocar/material.h"
#include "trocar/result.h"
#include "trocar/tissue_model.h"
#include "trocar/vec3.h"

namespace trocar {

struct PlateLoad {
  std::int32_t node = 0;
  double force = 0.0;  // N along +z (a downward load is negative)
};

struct PlateProblem {
  std::vector<Vec3> nodes;           // m; z is ignored
  std::vector<Triangle> triangles;   // any orientation
  Material material;                 // E, nu, thickness h > 0
  /// Clamped nodes: w = 0 at the node, and dw/dn = 0 on every mesh edge whose both ends are clamped.
  std::vector<std::int32_t> clamped_nodes;
  /// Simply supported nodes: w = 0 only (slopes free).
  std::vector<std::int32_t> supported_nodes;
  std::vector<PlateLoad> point_loads;
  double pressure = 0.0;             // Pa, uniform, along +z (downward load is negative)
};

struct PlateSolution {
  std::vector<double> deflection;  // (nnode) w at each node, m
  double max_abs_deflection = 0.0; // m, max |w| over nodes
  std::int32_t max_node = -1;      // node where it occurs
  double bending_stiffness = 0.0;  // D, N m
  std::int32_t dof_count = 0;      // nodes + edges
};

/// Assembles and solves (sparse Cholesky). Errors: bad material (h <= 0), bad indices, degenerate
/// triangles, a singular system (too few supports).
Result<PlateSolution> solve_plate(const PlateProblem& problem);

/// D = E h^3 / (12 (1 - nu^2)), N m.
double plate_bending_stiffness(const Material& material);

/// Structured triangle mesh of the rectangle [0,lx] x [0,ly] with nx x ny cells, each cut into two
/// triangles, the diagonal direction alternating cell by cell (checkerboard). Node index
/// i + j*(nx+1).
void build_plate_rect_mesh(double lx, double ly, int nx, int ny, std::vector<Vec3>* nodes,
                           std::vector<Triangle>* triangles);

}  // namespace trocar
