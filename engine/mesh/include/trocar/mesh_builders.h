// Mesh builders: node positions and spring/triangle/tet topology for the structured and
// unstructured meshes of the dissertation. Builders fill geometry, topology and spring roles; they
// leave spring constants, preloads and masses at zero for a parameterization (trocar/parameterize.h)
// to fill in. Rest lengths are the rest distances of the ends. Units: m.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "trocar/result.h"
#include "trocar/tissue_model.h"

namespace trocar {

/// 1D chain along +x starting at the origin. `positions` (m, strictly increasing x coordinates)
/// gives a non-uniform spacing and then `node_count` and `length` are ignored; if empty,
/// `node_count` (>= 2) nodes are spaced uniformly over `length` (> 0).
/// Structural springs join i and i+1; flexion springs (if enabled) join i and i+2.
struct ChainDef {
  std::int32_t node_count = 11;
  double length = 1.0;
  std::vector<double> positions;
  bool flexion_springs = true;
};
Result<TissueModel> build_chain(const ChainDef& def);

/// 2D rectangular grid in the z = 0 plane, (nx x ny) nodes with spacing (dx, dy).
/// Structural springs along x and y; shear springs on both cell diagonals if `shear`; flexion
/// springs to second neighbours along x and y if `flexion`. Surface triangles: two per cell,
/// counter-clockwise seen from +z. Node (i, j) has index j*nx + i; springs are grouped by their
/// lower node.
struct GridDef {
  std::int32_t nx = 5, ny = 5;
  double dx = 0.01, dy = 0.01;
  bool shear = true;
  bool flexion = false;
};
Result<TissueModel> build_grid(const GridDef& def);

/// 2D equilateral-triangle mesh in the z = 0 plane: `rows` rows of `cols` nodes, side `spacing`,
/// odd rows shifted by spacing/2. Structural springs on triangle edges; flexion springs (optional)
/// to the second neighbour along each of the three lattice directions (length 2*spacing). Node
/// (row r, column c) has index r*cols + c. Surface triangles counter-clockwise seen from +z.
struct EquilateralDef {
  std::int32_t cols = 6, rows = 6;
  double spacing = 0.01;
  bool flexion = false;
};
Result<TissueModel> build_equilateral(const EquilateralDef& def);

/// Options of build_triangle_mesh.
struct TriangleMeshOptions {
  /// Wang Ch. 6 flexion springs: one per interior edge, joining the two vertices opposite that
  /// edge ("striding" it). Added once even where two edges stride to the same pair (valence-4
  /// vertex) and skipped where the pair is already a mesh edge (valence-3 vertex).
  bool flexion_springs = false;
};

/// 2D unstructured triangle mesh in the z = 0 plane from node positions and triangles (e.g. a Gmsh
/// file). One structural spring per unique edge (plus flexion springs if asked). Degenerate
/// (zero-area) triangles, a triangle using a node twice, coincident nodes, nodes used by no
/// triangle, NaN coordinates and non-manifold edges (shared by more than two triangles) are
/// errors. If every node has the same z the triangles are stored counter-clockwise seen from +z
/// (reoriented where needed); otherwise neighbouring triangles must already agree in orientation.
Result<TissueModel> build_triangle_mesh(const std::vector<Vec3>& nodes,
                                        const std::vector<Triangle>& triangles,
                                        const std::string& source_name,
                                        const TriangleMeshOptions& options = {});

/// 3D cubic lattice of (nx x ny x nz) nodes with spacing `spacing`. Structural springs on cube edges;
/// face diagonals (kShear) and body diagonals (kBodyDiagonal) as options. Surface triangles on the
/// six faces, outward and counter-clockwise. Node (i, j, k) has index (k*ny + j)*nx + i.
struct CubicLatticeDef {
  std::int32_t nx = 4, ny = 4, nz = 4;
  double spacing = 0.01;
  bool face_diagonals = true;
  bool body_diagonals = true;
};
Result<TissueModel> build_cubic_lattice(const CubicLatticeDef& def);

/// 3D body-centred cubic (BCC) tetrahedral lattice: (nx x ny x nz) corner nodes with spacing
/// `spacing` plus one centre node per cell. Numbering by layers for locality: layer k is the
/// nx*ny corners at z = k*spacing (x fastest) followed by the (nx-1)*(ny-1) centres at
/// z = (k+1/2)*spacing; the top layer has corners only.
/// Interior cell faces carry four tets around the centre-centre edge; boundary faces carry the
/// cell's half-octahedron split into two tets along one face diagonal. Springs on the tetrahedra's
/// edges: corner-corner cube edges kStructural, the boundary faces' diagonals kShear, centre-corner
/// kBodyDiagonal, centre-centre kStructural. Tetrahedra listed (positive volume, each h^3/12, so
/// they fill the block exactly), surface triangles on the boundary (outward CCW).
struct BccLatticeDef {
  std::int32_t nx = 4, ny = 4, nz = 4;
  double spacing = 0.01;
};
Result<TissueModel> build_bcc_lattice(const BccLatticeDef& def);

/// 3D unstructured tetrahedral mesh from nodes and tets (e.g. a Gmsh file): one kStructural spring
/// per unique edge, boundary triangles (faces used by one tet) extracted with outward CCW order.
/// Errors: zero-volume or inverted tets (no silent reorientation: an inverted tet usually means
/// a broken file), a tet using a node twice, a face shared by more than two tets, NaN
/// coordinates, coincident nodes, nodes used by no tet, bad indices.
Result<TissueModel> build_tet_mesh(const std::vector<Vec3>& nodes,
                                   const std::vector<Tetrahedron>& tets,
                                   const std::string& source_name);

// ---- checks shared with the loaders (trocar/mesh_io.h) ----

/// Signed volume (m^3) of the tet (a, b, c, d): positive when (b-a, c-a, d-a) is right-handed,
/// the orientation every builder and loader stores.
double tet_signed_volume(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d);

/// Checks a triangle surface without building springs: indices in range, finite coordinates, no
/// triangle using a node twice, no coincident nodes, no zero-area triangle, no edge shared by more
/// than two triangles. Errors name `source_name` and the first bad triangle/node/edge.
Result<void> check_triangle_surface(const std::vector<Vec3>& nodes,
                                    const std::vector<Triangle>& triangles,
                                    const std::string& source_name);

}  // namespace trocar
