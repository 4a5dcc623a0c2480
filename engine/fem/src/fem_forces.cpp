// Elastic forces, energy and element rotations of the tetrahedral FEM (4- and 10-node tets).
#include <Eigen/Dense>
#include <cmath>

#include "fem_internal.h"
#include "trocar/fem.h"

namespace trocar {
namespace fem_detail {

Eigen::Matrix3d deformation_gradient(const FemModel& m, std::size_t e, std::span<const Vec3> pos) {
  Eigen::Matrix3d F = Eigen::Matrix3d::Zero();
  if (m.element_order == FemElementOrder::kQuadratic) {
    // F = sum_i x_i (grad N_i)^T at the element centroid (rest gradients precomputed)
    const auto& g = m.tet10_centroid_grad[e];
    for (int i = 0; i < 10; ++i) {
      const Vec3& x = pos[m.tet10[e][i]];
      for (int a = 0; a < 3; ++a)
        for (int b = 0; b < 3; ++b) F(a, b) += x[a] * g[i][b];
    }
    return F;
  }
  const auto& g = m.tet_grad[e];
  for (int i = 0; i < 4; ++i) {
    const Vec3& x = pos[m.tets[e].v[i]];
    for (int a = 0; a < 3; ++a)
      for (int b = 0; b < 3; ++b) F(a, b) += x[a] * g[i][b];
  }
  return F;
}

Eigen::Matrix3d element_rotation(const FemModel& m, std::size_t e, std::span<const Vec3> pos) {
  const Eigen::Matrix3d F = deformation_gradient(m, e, pos);
  if (!F.allFinite()) return Eigen::Matrix3d::Identity();
  Eigen::JacobiSVD<Eigen::Matrix3d> svd(F, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Eigen::Matrix3d U = svd.matrixU();
  const Eigen::Matrix3d V = svd.matrixV();
  Eigen::Matrix3d R = U * V.transpose();
  if (R.determinant() < 0.0) {
    // Reflection (inverted or flat element): flip the axis of the smallest singular value so R is a
    // proper rotation; the element then pushes back along that axis instead of settling inverted.
    U.col(2) *= -1.0;
    R = U * V.transpose();
  }
  return R;
}

void element_rotations(const FemModel& m, FemFormulation f, std::span<const Vec3> pos,
                       std::vector<Eigen::Matrix3d>* rot) {
  rot->resize(m.tets.size());
  for (std::size_t e = 0; e < m.tets.size(); ++e) {
    (*rot)[e] = f == FemFormulation::kCorotational ? element_rotation(m, e, pos)
                                                    : Eigen::Matrix3d::Identity();
  }
}

namespace {
template <int N>
void accumulate_forces_n(const FemModel& m, const std::vector<Eigen::Matrix3d>& rot,
                         std::span<const Vec3> pos, std::span<Vec3> force) {
  constexpr int D = 3 * N;
  for (std::size_t e = 0; e < m.tets.size(); ++e) {
    const std::int32_t* t = element_nodes(m, e);
    const Eigen::Matrix3d& R = rot[e];
    Eigen::Matrix<double, D, 1> u;
    for (int i = 0; i < N; ++i) {
      const Vec3& x = pos[t[i]];
      const Vec3& X = m.node_rest_pos[t[i]];
      const Eigen::Vector3d ux = R.transpose() * Eigen::Vector3d(x.x, x.y, x.z);
      u.template segment<3>(3 * i) = ux - Eigen::Vector3d(X.x, X.y, X.z);
    }
    const Eigen::Map<const Eigen::Matrix<double, D, D>> K(element_stiffness<N>(m, e));
    const Eigen::Matrix<double, D, 1> fl = K * u;
    for (int i = 0; i < N; ++i) {
      const Eigen::Vector3d fi = -(R * fl.template segment<3>(3 * i));
      force[t[i]] += Vec3(fi.x(), fi.y(), fi.z());
    }
  }
}
}  // namespace

// Element force f_e = -R K (R^T x - X), accumulated.
void accumulate_forces(const FemModel& m, const std::vector<Eigen::Matrix3d>& rot,
                       std::span<const Vec3> pos, std::span<Vec3> force) {
  with_element_size(m,
                    [&](auto n) { accumulate_forces_n<decltype(n)::value>(m, rot, pos, force); });
}

}  // namespace fem_detail

void fem_elastic_forces(const FemModel& model, FemFormulation formulation,
                        std::span<const Vec3> pos, std::span<Vec3> force) {
  for (Vec3& f : force) f = Vec3{};
  std::vector<Eigen::Matrix3d> rot;
  fem_detail::element_rotations(model, formulation, pos, &rot);
  fem_detail::accumulate_forces(model, rot, pos, force);
}

namespace {
template <int N>
double strain_energy_n(const FemModel& model, FemFormulation formulation,
                       std::span<const Vec3> pos) {
  constexpr int D = 3 * N;
  double energy = 0.0;
  for (std::size_t e = 0; e < model.tets.size(); ++e) {
    const Eigen::Matrix3d R = formulation == FemFormulation::kCorotational
                                  ? fem_detail::element_rotation(model, e, pos)
                                  : Eigen::Matrix3d::Identity();
    const std::int32_t* t = fem_detail::element_nodes(model, e);
    Eigen::Matrix<double, D, 1> u;
    for (int i = 0; i < N; ++i) {
      const Vec3& x = pos[t[i]];
      const Vec3& X = model.node_rest_pos[t[i]];
      u.template segment<3>(3 * i) =
          R.transpose() * Eigen::Vector3d(x.x, x.y, x.z) - Eigen::Vector3d(X.x, X.y, X.z);
    }
    const Eigen::Map<const Eigen::Matrix<double, D, D>> K(
        fem_detail::element_stiffness<N>(model, e));
    energy += 0.5 * u.dot(K * u);
  }
  return energy;
}
}  // namespace

double fem_strain_energy(const FemModel& model, FemFormulation formulation,
                         std::span<const Vec3> pos) {
  return fem_detail::with_element_size(
      model, [&](auto n) { return strain_energy_n<decltype(n)::value>(model, formulation, pos); });
}

int fem_inverted_count(const FemModel& model, std::span<const Vec3> pos) {
  int n = 0;
  const bool quadratic = model.element_order == FemElementOrder::kQuadratic;
  for (std::size_t e = 0; e < model.tets.size(); ++e) {
    if (quadratic ? fem_detail::t10_inverted(model, e, pos)
                  : fem_detail::deformation_gradient(model, e, pos).determinant() <= 0.0) {
      ++n;
    }
  }
  return n;
}

}  // namespace trocar
