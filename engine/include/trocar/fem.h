// Reference finite elements: linear and corotational linear tetrahedral FEM (4-node tets, constant
// strain), lumped mass, static solve and implicit-Euler dynamics.
//
// Two uses: (1) the oracle the accuracy study and the tests measure spring models against (small
// strain, the same material constants); (2) an alternative tissue model a scene can step instead of
// an MSD body. Like TissueModel/TissueState it is split into a const FemModel (geometry, material,
// per-element precomputation) and a mutable FemState (positions, velocities), so one model drives
// many states. SI units throughout: m, kg, N, s, Pa.
//
// Formulations
//   kLinear       f_e = -K_e (x_e - X_e): exact small-strain linear elasticity; rotations produce
//                 spurious strain (ghost forces), so it is only valid for small rotations.
//   kCorotational f_e = -R_e K_e (R_e^T x_e - X_e), R_e the rotation of the polar decomposition of
//                 the deformation gradient (computed by SVD with the reflection fixed so det R = +1;
//                 inverted elements therefore push back instead of producing NaN). Small strain,
//                 large rotation. The tangent used by the solvers ignores dR/dx (stiffness warping),
//                 so the static solve is a fixed-point iteration that converges linearly.
//
// Boundary conditions: node_kind kPinned nodes stay at their rest position; kKinematic nodes stay at
// whatever position the host put into FemState::pos (prescribed displacement: indentation, clamps
// that move). Both are Dirichlet conditions in the solvers; their reaction force is reported in
// FemState::force. node_fixed_axes holds single coordinates (rollers, symmetry planes).
#pragma once

#include <array>
#include <cstdint>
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

/// Static description of one FEM body. Build with build_fem_model(); do not edit the derived arrays.
struct FemModel {
  std::string name;
  Material material;               // E, nu, density used for every element
  double lambda = 0.0, mu = 0.0;   // Lame constants, Pa (derived from material)

  std::vector<Vec3> node_rest_pos;   // (nnode) m
  std::vector<double> node_mass;     // (nnode) kg, lumped: a quarter of each incident tet's mass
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

  /// Rayleigh damping of the dynamic solve: D = alpha M + beta K (alpha 1/s, beta s).
  double rayleigh_alpha = 0.0;
  double rayleigh_beta = 0.0;

  std::int32_t node_count() const { return static_cast<std::int32_t>(node_rest_pos.size()); }
  std::int32_t tet_count() const { return static_cast<std::int32_t>(tets.size()); }
};

/// Builds a model from nodes and tets. Tets with negative orientation are reordered; zero-volume
/// tets, bad indices, non-finite coordinates and impossible materials are errors naming `name`.
/// `fixed_nodes` become kPinned. Mass needs material.density > 0.
Result<FemModel> build_fem_model(const std::vector<Vec3>& nodes,
                                 const std::vector<Tetrahedron>& tets, const Material& material,
                                 const std::vector<std::int32_t>& fixed_nodes,
                                 const std::string& name);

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
  std::vector<FemFaceTraction> tractions;  // distributed as area/3 to each corner (exact for linear)
  Vec3 body_acceleration;                  // m/s^2 (gravity), times lumped mass
};

/// Total nodal load vector of `loads` on the rest configuration (N per node, nnode entries).
std::vector<Vec3> fem_load_vector(const FemModel& model, const FemLoads& loads);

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

/// Number of tets with det F <= 0 at `pos`.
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
