// Elastic forces, energy and element rotations of the tetrahedral FEM.
#include <Eigen/Dense>
#include <cmath>

#include "fem_internal.h"
#include "trocar/fem.h"

namespace trocar {
namespace fem_detail {

Eigen::Matrix3d deformation_gradient(const FemModel& m, std::size_t e, std::span<const Vec3> pos) {
  Eigen::Matrix3d F = Eigen::Matrix3d::Zero();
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

// Element force f_e = -R K (R^T x - X), accumulated.
void accumulate_forces(const FemModel& m, const std::vector<Eigen::Matrix3d>& rot,
                       std::span<const Vec3> pos, std::span<Vec3> force) {
  for (std::size_t e = 0; e < m.tets.size(); ++e) {
    const auto& t = m.tets[e];
    const Eigen::Matrix3d& R = rot[e];
    Eigen::Matrix<double, 12, 1> u;
    for (int i = 0; i < 4; ++i) {
      const Vec3& x = pos[t.v[i]];
      const Vec3& X = m.node_rest_pos[t.v[i]];
      const Eigen::Vector3d ux = R.transpose() * Eigen::Vector3d(x.x, x.y, x.z);
      u.segment<3>(3 * i) = ux - Eigen::Vector3d(X.x, X.y, X.z);
    }
    const Eigen::Map<const Eigen::Matrix<double, 12, 12>> K(m.tet_stiffness[e].data());
    const Eigen::Matrix<double, 12, 1> fl = K * u;
    for (int i = 0; i < 4; ++i) {
      const Eigen::Vector3d fi = -(R * fl.segment<3>(3 * i));
      force[t.v[i]] += Vec3(fi.x(), fi.y(), fi.z());
    }
  }
}

}  // namespace fem_detail

void fem_elastic_forces(const FemModel& model, FemFormulation formulation,
                        std::span<const Vec3> pos, std::span<Vec3> force) {
  for (Vec3& f : force) f = Vec3{};
  std::vector<Eigen::Matrix3d> rot;
  fem_detail::element_rotations(model, formulation, pos, &rot);
  fem_detail::accumulate_forces(model, rot, pos, force);
}

double fem_strain_energy(const FemModel& model, FemFormulation formulation,
                         std::span<const Vec3> pos) {
  double energy = 0.0;
  for (std::size_t e = 0; e < model.tets.size(); ++e) {
    const Eigen::Matrix3d R = formulation == FemFormulation::kCorotational
                                  ? fem_detail::element_rotation(model, e, pos)
                                  : Eigen::Matrix3d::Identity();
    Eigen::Matrix<double, 12, 1> u;
    for (int i = 0; i < 4; ++i) {
      const Vec3& x = pos[model.tets[e].v[i]];
      const Vec3& X = model.node_rest_pos[model.tets[e].v[i]];
      u.segment<3>(3 * i) = R.transpose() * Eigen::Vector3d(x.x, x.y, x.z) - Eigen::Vector3d(X.x, X.y, X.z);
    }
    const Eigen::Map<const Eigen::Matrix<double, 12, 12>> K(model.tet_stiffness[e].data());
    energy += 0.5 * u.dot(K * u);
  }
  return energy;
}

int fem_inverted_count(const FemModel& model, std::span<const Vec3> pos) {
  int n = 0;
  for (std::size_t e = 0; e < model.tets.size(); ++e) {
    if (fem_detail::deformation_gradient(model, e, pos).determinant() <= 0.0) ++n;
  }
  return n;
}

}  // namespace trocar
