// Internals shared by the FEM sources (not a public header).
#pragma once

#include <Eigen/Dense>
#include <array>
#include <span>
#include <type_traits>
#include <vector>

#include "trocar/fem.h"

namespace trocar::fem_detail {

/// Node list of element e: 4 corners (linear) or the 10 T10 nodes (quadratic).
inline const std::int32_t* element_nodes(const FemModel& m, std::size_t e) {
  return m.element_order == FemElementOrder::kQuadratic ? m.tet10[e].data() : m.tets[e].v;
}
/// Rest stiffness of element e, (3N x 3N) column-major.
template <int N>
const double* element_stiffness(const FemModel& m, std::size_t e) {
  if constexpr (N == 10) {
    return m.tet10_stiffness[e].data();
  } else {
    return m.tet_stiffness[e].data();
  }
}
/// Calls fn(std::integral_constant<int, N>) with N = nodes per element, so element loops are
/// compiled once per order with fixed-size matrices (the linear path is the former code).
template <typename Fn>
decltype(auto) with_element_size(const FemModel& m, Fn&& fn) {
  if (m.element_order == FemElementOrder::kQuadratic) return fn(std::integral_constant<int, 10>{});
  return fn(std::integral_constant<int, 4>{});
}

// ---- geometry shared by the 4- and 10-node builders (fem_model.cpp) ----

/// Signed volume of the tet (a, b, c, d), m^3 (positive when (b-a, c-a, d-a) is right-handed).
double signed_volume(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d);
/// Rest gradients of the four linear shape functions of a tet of positive `volume` (1/m).
std::array<Vec3, 4> shape_gradients(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d,
                                    double volume);
/// A model with its name, material, Lame constants and free, massless rest nodes; no elements yet.
FemModel model_with_nodes(const std::vector<Vec3>& nodes, const Material& material,
                          const std::string& name);
/// Length of the diagonal of the nodes' bounding box, m (the scale of the zero-volume test).
double bbox_diagonal(const std::vector<Vec3>& nodes);
/// Faces that belong to exactly one tet, oriented outward (corner indices).
std::vector<Triangle> boundary_faces(const std::vector<Tetrahedron>& tets);

/// Deformation gradient of element e (linear: the constant F; quadratic: F at the centroid).
Eigen::Matrix3d deformation_gradient(const FemModel& m, std::size_t e, std::span<const Vec3> pos);
/// Rotation of the polar decomposition of F (SVD, reflection fixed so det R = +1).
Eigen::Matrix3d element_rotation(const FemModel& m, std::size_t e, std::span<const Vec3> pos);
/// Per-element rotations (identity for the linear formulation).
void element_rotations(const FemModel& m, FemFormulation f, std::span<const Vec3> pos,
                       std::vector<Eigen::Matrix3d>* rot);
/// force += -R K (R^T x - X) for every element.
void accumulate_forces(const FemModel& m, const std::vector<Eigen::Matrix3d>& rot,
                       std::span<const Vec3> pos, std::span<Vec3> force);

// ---- T10 shape functions and quadrature (fem_quadratic.cpp) ----

/// A quadrature point in barycentric coordinates L (L[0] = 1 - xi - eta - zeta) with its weight as
/// a fraction of the element volume (the weights sum to 1).
struct TetQuadPoint {
  double L[4];
  double w;
};
/// 4-point degree-2 rule: exact for the stiffness of straight-sided T10 (B^T D B is quadratic).
std::span<const TetQuadPoint> tet_rule4();
/// Keast's 15-point degree-5 rule, positive weights: curved-element stiffness, HRZ mass, Jacobian
/// checks.
std::span<const TetQuadPoint> tet_rule15();
/// Values of the 10 shape functions at L (corners L_i (2 L_i - 1), mid-edge 4 L_i L_j).
void t10_shape(const double L[4], double N[10]);
/// Derivatives dN_i/dxi_k (k = xi, eta, zeta) of the 10 shape functions at L.
void t10_shape_derivatives(const double L[4], double dN[10][3]);
/// True if det(dx/dxi) <= 0 at any point of the 15-point rule for element e at positions x.
bool t10_inverted(const FemModel& m, std::size_t e, std::span<const Vec3> x);

}  // namespace trocar::fem_detail
