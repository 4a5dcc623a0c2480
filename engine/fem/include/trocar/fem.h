// Reference finite elements: linear and corotational linear tetrahedral FEM on 4-node tets
// (constant strain) or 10-node tets (quadratic, isoparametric), lumped mass, static solve and
// implicit-Euler dynamics.
//
// Two uses: (1) the oracle the accuracy study and the tests measure spring models against (small
// strain, the same material constants); (2) an alternative tissue model a scene can step instead of
// an MSD body. Like TissueModel/TissueState it is split into a const FemModel (geometry, material,
// per-element precomputation) and a mutable FemState (positions, velocities), so one model drives
// many states. SI units throughout: m, kg, N, s, Pa.
//
// Element orders (FemModel::element_order; one FemModel/FemState/solver API for both)
//   kLinear     4-node tets from build_fem_model: constant strain, locks in bending (a cantilever
//               with L/h = 10 is 11 % too stiff at 6 elements through the thickness).
//   kQuadratic  10-node tets from build_fem_model_quadratic (a 4-node mesh plus one shared mid-edge
//               node per edge, numbered after the corners; boundary mid-edge nodes may be moved
//               onto the true curved surface by a callback) or build_fem_model_t10. Stiffness
//               30x30 per element, precomputed: 4-point rule for straight-sided elements (exact),
//               Keast's 15-point rule for curved ones. Mass: HRZ lumping (consistent diagonal
//               int N_i^2 dV scaled to the element mass: 1/36 per corner, 4/27 per mid-edge node of
//               a straight T10), because row-sum lumping gives T10 corners the negative mass
//               -1/20. Face tractions are integrated over the 6-node faces (uniform traction on a
//               flat face: corners 0, mid-edge nodes A/3 each; that is the consistent load).
//               Corotational T10 take R from F at the element centroid of the quadratic field.
//               Measured (tests/fem; `trocar bench fem-convergence` prints the tables):
//                 cantilever L/h = 10, nu = 0, vs Timoshenko: -0.155 %, -0.0145 %, -0.0030 % at
//                 1/2/3 elements through the thickness (T4: -45 %, -18 %, -8.8 % at 2/4/6); at
//                 nu = 0.3 the fully clamped face adds Poisson restraint and T10 converges to
//                 about -0.8 % (-0.87 % at 3);
//                 shaft torsion vs T L/(G J), work-conjugate twist, curved boundary: -2.5 %,
//                 -0.088 %, -0.012 % at 1/2/3 rings (T4: -62 %, -26 %, -8.0 % at 2/4/8 rings);
//                 straight-sided T10 model the inscribed polygon (-2.3 % at 3 rings);
//                 uniaxial tension (patch test) exact to 1e-9 for both orders.
//
// Formulations
//   kLinear       f_e = -K_e (x_e - X_e): exact small-strain linear elasticity; rotations produce
//                 spurious strain (ghost forces), so it is only valid for small rotations.
//   kCorotational f_e = -R_e K_e (R_e^T x_e - X_e), R_e the rotation of the polar decomposition of
//                 the deformation gradient (computed by SVD with the reflection fixed so det R =
//                 +1; inverted elements therefore push back instead of producing NaN). Small
//                 strain, large rotation. The tangent used by the solvers ignores dR/dx (stiffness
//                 warping), so the static solve is a fixed-point iteration that converges linearly.
//
// Boundary conditions: node_kind kPinned nodes stay at their rest position; kKinematic nodes stay
// at whatever position the host put into FemState::pos (prescribed displacement: indentation,
// clamps that move). Both are Dirichlet conditions in the solvers; their reaction force is reported
// in FemState::force. node_fixed_axes holds single coordinates (rollers, symmetry planes).
#pragma once

#include <array>
#include <cstdint>
#include <functional>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "trocar/material.h"
#include "trocar/result.h"
#include "trocar/step.h"
#include "trocar/tissue_model.h"
#include "trocar/vec3.h"

namespace trocar {

enum class FemFormulation : std::uint8_t {
  kLinear = 0,        ///< "linear"
  kCorotational = 1,  ///< "corotational"
};
const char* fem_formulation_name(FemFormulation f);
bool parse_fem_formulation(const std::string& name, FemFormulation* out);

enum class FemElementOrder : std::uint8_t {
  kLinear = 0,     ///< 4-node constant-strain tets (build_fem_model)
  kQuadratic = 1,  ///< 10-node isoparametric tets (build_fem_model_quadratic / build_fem_model_t10)
};

/// Mid-edge node of one edge of a quadratic model (a < b: the corner nodes).
struct FemEdgeNode {
  std::int32_t a = 0, b = 0, mid = 0;
};

/// Static description of one FEM body. Build with build_fem_model() (4-node) or
/// build_fem_model_quadratic() (10-node); do not edit the derived arrays.
struct FemModel {
  std::string name;
  Material material;               // E, nu, density used for every element
  double lambda = 0.0, mu = 0.0;   // Lame constants, Pa (derived from material)

  std::vector<Vec3> node_rest_pos;   // (nnode) m
  std::vector<double> node_mass;     // (nnode) kg, lumped: linear: a quarter of each incident
                                     //   tet's mass; quadratic: HRZ (see the header comment)
  std::vector<NodeKind> node_kind;   // (nnode)
  /// (nnode) per-axis Dirichlet mask for free nodes: bit a set = coordinate a held at its value in
  /// FemState::pos (rollers, symmetry planes). Ignored for pinned/kinematic nodes (all held).
  std::vector<std::uint8_t> node_fixed_axes;
  std::vector<Tetrahedron> tets;     // (ntet) positive volume orientation (fixed up on build)
  std::vector<Triangle> surface_triangles;  // boundary faces, outward normals

  // per-element precomputation
  std::vector<double> tet_volume;                  // (ntet) m^3, rest volume
  std::vector<std::array<Vec3, 4>> tet_grad;       // (ntet) rest gradients of the 4 shape functions, 1/m
  std::vector<std::array<double, 144>> tet_stiffness;  // (ntet) 12x12 rest K_e, column-major, N/m
                                                       //   (linear order only; empty for T10)

  // ---- quadratic order only (all empty for linear models) ----
  FemElementOrder element_order = FemElementOrder::kLinear;
  /// (ntet) T10 connectivity: entries 0-3 are the corners (= tets[e]), 4-9 the mid-edge nodes of
  /// the edges 01, 12, 20, 03, 13, 23 (the VTK_QUADRATIC_TETRA order). For T10 `tets` keeps the
  /// corner tets (surface, rendering), tet_volume the isoparametric volume and tet_grad the
  /// gradients of the straight corner tet.
  std::vector<std::array<std::int32_t, 10>> tet10;
  std::vector<std::array<double, 900>> tet10_stiffness;  // (ntet) 30x30 rest K_e, column-major, N/m
  /// (ntet) rest gradients of the 10 shape functions at the centroid, 1/m (corotational R)
  std::vector<std::array<Vec3, 10>> tet10_centroid_grad;
  std::vector<FemEdgeNode> edge_nodes;  // sorted by (a, b); see fem_mid_edge_node

  /// Rayleigh damping of the dynamic solve: D = alpha M + beta K (alpha 1/s, beta s).
  double rayleigh_alpha = 0.0;
  double rayleigh_beta = 0.0;

  std::int32_t node_count() const { return static_cast<std::int32_t>(node_rest_pos.size()); }
  std::int32_t tet_count() const { return static_cast<std::int32_t>(tets.size()); }
  /// Nodes per element: 4 (linear) or 10 (quadratic).
  int element_node_count() const { return element_order == FemElementOrder::kQuadratic ? 10 : 4; }
};

/// Builds a model from nodes and tets. Tets with negative orientation are reordered; zero-volume
/// tets, bad indices, non-finite coordinates and impossible materials are errors naming `name`.
/// `fixed_nodes` become kPinned. Mass needs material.density > 0.
Result<FemModel> build_fem_model(const std::vector<Vec3>& nodes,
                                 const std::vector<Tetrahedron>& tets, const Material& material,
                                 const std::vector<std::int32_t>& fixed_nodes,
                                 const std::string& name);

/// Options of the quadratic builder.
struct FemQuadraticOptions {
  /// Optional: moves the mid-edge node of every boundary edge (an edge of a boundary face of the
  /// corner mesh). Called with the straight midpoint and the two corner positions (m); returns the
  /// node's rest position, e.g. the point on the true curved surface (a cylinder's circle), which
  /// makes the boundary elements curved (isoparametric). Empty: all mid-edge nodes stay straight.
  std::function<Vec3(const Vec3& midpoint, const Vec3& a, const Vec3& b)> place_boundary_midnode;
};

/// Builds a quadratic (10-node tet) model from a 4-node tet mesh: nodes 0..n-1 are `nodes` (same
/// numbering), one shared mid-edge node per edge is appended after them. `fixed_nodes` (corner
/// indices) become kPinned, and so does the mid-edge node of every edge whose two corners are both
/// pinned (a clamped face clamps its mid-edge nodes). Errors as build_fem_model, plus a Jacobian
/// det <= 0 at any quadrature point (a mid-edge node moved too far) naming `name`.
Result<FemModel> build_fem_model_quadratic(const std::vector<Vec3>& nodes,
                                           const std::vector<Tetrahedron>& tets,
                                           const Material& material,
                                           const std::vector<std::int32_t>& fixed_nodes,
                                           const std::string& name,
                                           const FemQuadraticOptions& options = {});

/// Builds a quadratic model from explicit 10-node connectivity (node order as FemModel::tet10).
/// Corner orientation is repaired (the mid-edge entries are permuted with it); an edge shared by
/// two elements must use the same mid-edge node. `fixed_nodes` become kPinned (nothing implied).
Result<FemModel> build_fem_model_t10(const std::vector<Vec3>& nodes,
                                     const std::vector<std::array<std::int32_t, 10>>& tets10,
                                     const Material& material,
                                     const std::vector<std::int32_t>& fixed_nodes,
                                     const std::string& name);

/// Mid-edge node of the edge (a, b) of a quadratic model, or -1 (linear model, no such edge).
std::int32_t fem_mid_edge_node(const FemModel& model, std::int32_t a, std::int32_t b);

/// Builds a model from the tetrahedra of a TissueModel (e.g. from build_bcc_lattice or
/// build_tet_mesh); node kinds are copied (pinned stays pinned, kinematic stays kinematic).
Result<FemModel> fem_model_from_tissue(const TissueModel& tissue, const Material& material);

/// Mutable state of one FEM body; arrays have the model's node count.
struct FemState {
  std::vector<Vec3> pos;             // m
  std::vector<Vec3> vel;             // m/s
  std::vector<Vec3> force;           // N, output: internal + external force of the last evaluation
                                     //    (on fixed nodes: minus the support reaction)
  std::vector<Vec3> external_force;  // N, per-node force applied by the host (kept until changed)
  double time = 0.0;
  std::uint64_t step_count = 0;
};
FemState make_fem_rest_state(const FemModel& model);

/// Distributed loads, added to FemState::external_force by the solvers.
struct FemPointLoad {
  std::int32_t node = 0;
  Vec3 force;  // N
};
struct FemFaceTraction {
  Triangle face;        // three node indices; the face normal follows the right-hand rule
  Vec3 traction;        // Pa, force per rest area, applied in addition to `pressure`
  double pressure = 0;  // Pa, acts against the face normal (positive pushes into the body)
};
struct FemLoads {
  std::vector<FemPointLoad> point_loads;
  /// Linear order: distributed as area/3 to each corner (exact for linear elements). Quadratic
  /// order: integrated over the (possibly curved) 6-node face with its quadratic shape functions
  /// (7-point rule); a uniform traction on a flat face then loads only the mid-edge nodes (A/3
  /// each) and gives the corners exactly zero, which is the consistent load, not a bug.
  std::vector<FemFaceTraction> tractions;
  Vec3 body_acceleration;                  // m/s^2 (gravity), times lumped mass
};

/// Total nodal load vector of `loads` on the rest configuration (N per node, nnode entries).
std::vector<Vec3> fem_load_vector(const FemModel& model, const FemLoads& loads);

/// Traction (Pa) as a function of the rest position x (m) and the outward unit normal n.
using FemTractionField = std::function<Vec3(const Vec3& x, const Vec3& n)>;
/// Adds to `f` (nnode entries) the consistent nodal forces of a traction field on boundary face
/// `face` (3 corner nodes, normal by the right-hand rule; quadratic models use the face's mid-edge
/// nodes and its curved geometry), integrated with a 7-point degree-5 triangle rule. For fields
/// that vary over a face (torsion shear T r / J) this is exact where a per-face constant is not.
void fem_add_face_load(const FemModel& model, const Triangle& face,
                       const FemTractionField& traction, std::span<Vec3> f);

struct FemStaticSettings {
  FemFormulation formulation = FemFormulation::kLinear;
  LinearSolver linear_solver = LinearSolver::kSparseCholesky;
  int max_iterations = 50;            // corotational fixed-point iterations (linear: 1 solve)
  double relative_tolerance = 1e-8;   // |free residual| / |applied load| (round-off floor ~1e-10)
  int max_cg_iterations = 5000;
  double cg_tolerance = 1e-12;
};
struct FemStaticReport {
  bool converged = false;
  int iterations = 0;
  double relative_residual = 0.0;
  int inverted_elements = 0;  // tets with det F <= 0 at the solution
};
/// Moves state.pos of free nodes to the equilibrium under `loads` + state.external_force with the
/// fixed/kinematic nodes held; velocities set to zero; state.force gets the final residual forces.
FemStaticReport fem_solve_static(const FemModel& model, FemState& state, const FemLoads& loads,
                                 const FemStaticSettings& settings = {});

struct FemStepSettings {
  FemFormulation formulation = FemFormulation::kCorotational;
  double dt = 1e-3;  // s
  LinearSolver linear_solver = LinearSolver::kSparseCholesky;
  int max_cg_iterations = 500;
  double cg_tolerance = 1e-10;
};

/// Scratch memory (assembled matrices, factorisations); reusable across steps of one model. For the
/// linear formulation with a fixed dt the factorisation is computed once and reused.
class FemWorkspace {
 public:
  FemWorkspace();
  ~FemWorkspace();
  FemWorkspace(FemWorkspace&&) noexcept;
  FemWorkspace& operator=(FemWorkspace&&) noexcept;
  struct Impl;
  Impl& impl() { return *impl_; }

 private:
  std::unique_ptr<Impl> impl_;
};

/// One linearly-implicit (backward) Euler step (Baraff-Witkin form, one Newton iteration):
///   (M + dt D + dt^2 K) dv = dt (f_el(x) - D v + f_ext - dt K v),  v += dv,  x += dt v
/// with K the (warped) stiffness at the current rotations. Kinematic nodes advance by their
/// velocity; pinned nodes stay. Flags: kStepNonFinite, kStepLinearNotConverged.
StepReport fem_step(const FemModel& model, FemState& state, const FemLoads& loads,
                    const FemStepSettings& settings, FemWorkspace& workspace);

/// Elastic force on every node at `pos` (nnode entries, overwritten), N.
void fem_elastic_forces(const FemModel& model, FemFormulation formulation,
                        std::span<const Vec3> pos, std::span<Vec3> force);

/// Elastic strain energy at `pos`, J (corotational: of the unrotated displacement).
double fem_strain_energy(const FemModel& model, FemFormulation formulation,
                         std::span<const Vec3> pos);

/// Number of tets with det F <= 0 at `pos` (quadratic: at any of the 15 quadrature points).
int fem_inverted_count(const FemModel& model, std::span<const Vec3> pos);

/// Approximate heap bytes of the model (for reports).
std::size_t fem_model_bytes(const FemModel& model);

// ---- structured meshes for tests and benchmarks (boxes and cylinders) ----

struct TetMesh {
  std::vector<Vec3> nodes;
  std::vector<Tetrahedron> tets;
};
/// Box [0,lx] x [0,ly] x [0,lz] split into nx*ny*nz hexahedra of 6 tets each (Kuhn split, conforming).
TetMesh build_box_tets(double lx, double ly, double lz, int nx, int ny, int nz);
/// Cylinder of radius r along +z from z = 0 to z = length: an n_r-ring polar grid of the disc
/// (wedges at the centre, n_theta sectors) extruded in n_z layers, every prism split into tets.
TetMesh build_cylinder_tets(double radius, double length, int n_r, int n_theta, int n_z);

}  // namespace trocar
