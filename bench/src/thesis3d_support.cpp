// Helpers of the 3D (Ch. 7) validation cases; see thesis3d_support.h.
#include "trocar/bench/thesis3d.h"

#include <Eigen/Sparse>
#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <limits>
#include <random>

#include "trocar/mesh_builders.h"
#include "trocar/mesh_io.h"
#include "trocar/static_solve.h"

namespace trocar::bench::thesis3d {

LinearStaticResult solve_linear_static(const TissueModel& model,
                                       const std::vector<DofConstraint>& constraints,
                                       const std::vector<Vec3>& force) {
  const std::size_t n = model.node_rest_pos.size();
  const std::size_t ndof = 3 * n;
  std::vector<int> fixed(ndof, 0);
  Eigen::VectorXd uc = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(ndof));
  for (const auto& c : constraints) {
    const std::size_t d = 3 * static_cast<std::size_t>(c.node) + static_cast<std::size_t>(c.axis);
    fixed[d] = 1;
    uc[static_cast<Eigen::Index>(d)] = c.value;
  }
  std::vector<Eigen::Index> free_index(ndof, -1);
  Eigen::Index nfree = 0;
  for (std::size_t d = 0; d < ndof; ++d)
    if (!fixed[d]) free_index[d] = nfree++;

  // Full K as triplets (needed for reactions), then the free-free block and the right-hand side.
  std::vector<Eigen::Triplet<double>> full;
  full.reserve(model.spring_nodes.size() * 36);
  for (std::size_t s = 0; s < model.spring_nodes.size(); ++s) {
    const auto [a, b] = model.spring_nodes[s];
    const Vec3 d = model.node_rest_pos[static_cast<std::size_t>(b)] -
                   model.node_rest_pos[static_cast<std::size_t>(a)];
    const Vec3 e = d / norm(d);
    const double k = model.spring_stiffness[s];
    if (k == 0.0) continue;
    const std::int32_t nodes[2] = {a, b};
    for (int p = 0; p < 2; ++p)
      for (int q = 0; q < 2; ++q) {
        const double sign = p == q ? 1.0 : -1.0;
        for (int i = 0; i < 3; ++i)
          for (int j = 0; j < 3; ++j)
            full.emplace_back(3 * nodes[p] + i, 3 * nodes[q] + j, sign * k * e[i] * e[j]);
      }
  }
  Eigen::SparseMatrix<double> K(static_cast<Eigen::Index>(ndof), static_cast<Eigen::Index>(ndof));
  K.setFromTriplets(full.begin(), full.end());

  Eigen::VectorXd rhs = Eigen::VectorXd::Zero(nfree);
  if (!force.empty())
    for (std::size_t d = 0; d < ndof; ++d)
      if (!fixed[d]) rhs[free_index[d]] = force[d / 3][static_cast<int>(d % 3)];
  const Eigen::VectorXd Kuc = K * uc;
  std::vector<Eigen::Triplet<double>> ff;
  for (int col = 0; col < K.outerSize(); ++col)
    for (Eigen::SparseMatrix<double>::InnerIterator it(K, col); it; ++it) {
      const Eigen::Index fr = free_index[static_cast<std::size_t>(it.row())];
      const Eigen::Index fc = free_index[static_cast<std::size_t>(it.col())];
      if (fr >= 0 && fc >= 0) ff.emplace_back(fr, fc, it.value());
    }
  for (std::size_t d = 0; d < ndof; ++d)
    if (!fixed[d]) rhs[free_index[d]] -= Kuc[static_cast<Eigen::Index>(d)];
  Eigen::SparseMatrix<double> Kff(nfree, nfree);
  Kff.setFromTriplets(ff.begin(), ff.end());

  LinearStaticResult out;
  Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> ldlt(Kff);
  if (ldlt.info() != Eigen::Success) return out;
  const Eigen::VectorXd uf = ldlt.solve(rhs);
  if (ldlt.info() != Eigen::Success || !uf.allFinite()) return out;
  Eigen::VectorXd u = uc;
  for (std::size_t d = 0; d < ndof; ++d)
    if (!fixed[d]) u[static_cast<Eigen::Index>(d)] = uf[free_index[d]];
  // Reject a singular solve (LDLT of a semi-definite matrix can "succeed"): check the residual.
  const Eigen::VectorXd r = Kff * uf - rhs;
  if (r.norm() > 1e-8 * std::max(rhs.norm(), (Kff * uf).norm() + 1e-300)) return out;
  const Eigen::VectorXd Ku = K * u;
  out.u.resize(n);
  out.reaction.assign(n, Vec3{});
  for (std::size_t i = 0; i < n; ++i) {
    out.u[i] = {u[static_cast<Eigen::Index>(3 * i)], u[static_cast<Eigen::Index>(3 * i + 1)],
                u[static_cast<Eigen::Index>(3 * i + 2)]};
    for (int a = 0; a < 3; ++a)
      if (fixed[3 * i + static_cast<std::size_t>(a)])
        out.reaction[i][a] = Ku[static_cast<Eigen::Index>(3 * i + static_cast<std::size_t>(a))];
  }
  out.ok = true;
  return out;
}

void bounds(const TissueModel& model, Vec3* lo, Vec3* hi) {
  Vec3 l{std::numeric_limits<double>::infinity(), std::numeric_limits<double>::infinity(),
         std::numeric_limits<double>::infinity()};
  Vec3 h = -l;
  for (const Vec3& p : model.node_rest_pos)
    for (int a = 0; a < 3; ++a) {
      l[a] = std::min(l[a], p[a]);
      h[a] = std::max(h[a], p[a]);
    }
  *lo = l;
  *hi = h;
}

UniaxialResult uniaxial_linear(const TissueModel& model, int axis, double strain) {
  Vec3 lo, hi;
  bounds(model, &lo, &hi);
  const double tol = 1e-9 * norm(hi - lo);
  const int lat[2] = {(axis + 1) % 3 < (axis + 2) % 3 ? (axis + 1) % 3 : (axis + 2) % 3,
                      (axis + 1) % 3 < (axis + 2) % 3 ? (axis + 2) % 3 : (axis + 1) % 3};
  const double length = hi[axis] - lo[axis];
  std::vector<DofConstraint> cons;
  // Pins against rigid motion: the node nearest the low corner fixes both lateral translations,
  // the one nearest (lo + extent along lat[0]) fixes lat[1] (rotation about the axis).
  std::int32_t corner = -1, side = -1;
  double best_corner = 1e300, best_side = 1e300;
  Vec3 side_point = lo;
  side_point[lat[0]] = hi[lat[0]];
  for (std::int32_t i = 0; i < model.node_count(); ++i) {
    const Vec3& p = model.node_rest_pos[static_cast<std::size_t>(i)];
    if (std::abs(p[axis] - lo[axis]) <= tol) {
      cons.push_back({i, axis, 0.0});
      const double dc = norm(p - lo), ds = norm(p - side_point);
      if (dc < best_corner) { best_corner = dc; corner = i; }
      if (ds < best_side) { best_side = ds; side = i; }
    } else if (std::abs(p[axis] - hi[axis]) <= tol) {
      cons.push_back({i, axis, strain * length});
    }
  }
  UniaxialResult out;
  if (corner < 0 || side < 0 || corner == side) return out;
  // Both pinned nodes lie on the plane lat[1] = lo, so a homogeneous lateral contraction about
  // the corner gives zero there: the pins add no force to the uniaxial solution.
  cons.push_back({corner, lat[0], 0.0});
  cons.push_back({corner, lat[1], 0.0});
  cons.push_back({side, lat[1], 0.0});
  const LinearStaticResult r = solve_linear_static(model, cons);
  if (!r.ok) return out;
  double reaction = 0.0;
  double mean_lo[2] = {0, 0}, mean_hi[2] = {0, 0};
  int cnt_lo[2] = {0, 0}, cnt_hi[2] = {0, 0};
  for (std::size_t i = 0; i < model.node_rest_pos.size(); ++i) {
    const Vec3& p = model.node_rest_pos[i];
    if (std::abs(p[axis] - hi[axis]) <= tol) reaction += r.reaction[i][axis];
    for (int l = 0; l < 2; ++l) {
      if (std::abs(p[lat[l]] - lo[lat[l]]) <= tol) { mean_lo[l] += r.u[i][lat[l]]; ++cnt_lo[l]; }
      if (std::abs(p[lat[l]] - hi[lat[l]]) <= tol) { mean_hi[l] += r.u[i][lat[l]]; ++cnt_hi[l]; }
    }
  }
  double area = 1.0;
  for (int l = 0; l < 2; ++l) area *= hi[lat[l]] - lo[lat[l]];
  out.young = reaction / (area * strain);
  for (int l = 0; l < 2; ++l) {
    if (cnt_lo[l] == 0 || cnt_hi[l] == 0) return out;
    const double lateral = (mean_hi[l] / cnt_hi[l] - mean_lo[l] / cnt_lo[l]) /
                           (hi[lat[l]] - lo[lat[l]]);
    out.nu_lateral[l] = -lateral / strain;
  }
  out.ok = true;
  return out;
}

namespace {

// Tributary area (1/3 of each surface triangle lying in the plane x_axis = value) per node.
std::vector<double> face_areas(const TissueModel& model, int axis, double value, double tol) {
  std::vector<double> a(model.node_rest_pos.size(), 0.0);
  for (const auto& t : model.surface_triangles) {
    const Vec3& p0 = model.node_rest_pos[static_cast<std::size_t>(t.v[0])];
    const Vec3& p1 = model.node_rest_pos[static_cast<std::size_t>(t.v[1])];
    const Vec3& p2 = model.node_rest_pos[static_cast<std::size_t>(t.v[2])];
    if (std::abs(p0[axis] - value) > tol || std::abs(p1[axis] - value) > tol ||
        std::abs(p2[axis] - value) > tol)
      continue;
    const double area = 0.5 * norm(cross(p1 - p0, p2 - p0));
    for (int c = 0; c < 3; ++c) a[static_cast<std::size_t>(t.v[c])] += area / 3.0;
  }
  return a;
}

// Least-squares slope of u against x over the selected nodes.
double slope(const std::vector<double>& x, const std::vector<double>& u) {
  double mx = 0.0, mu = 0.0;
  for (std::size_t i = 0; i < x.size(); ++i) { mx += x[i]; mu += u[i]; }
  mx /= static_cast<double>(x.size());
  mu /= static_cast<double>(x.size());
  double sxx = 0.0, sxu = 0.0;
  for (std::size_t i = 0; i < x.size(); ++i) {
    sxx += (x[i] - mx) * (x[i] - mx);
    sxu += (x[i] - mx) * (u[i] - mu);
  }
  return sxx > 0.0 ? sxu / sxx : 0.0;
}

}  // namespace

StretchResult stretch_static(const TissueModel& model, int axis, double force) {
  StretchResult out;
  Vec3 lo, hi;
  bounds(model, &lo, &hi);
  const double tol = 1e-6 * norm(hi - lo);
  const std::vector<double> a_lo = face_areas(model, axis, lo[axis], tol);
  const std::vector<double> a_hi = face_areas(model, axis, hi[axis], tol);
  double A_lo = 0.0, A_hi = 0.0;
  for (double v : a_lo) A_lo += v;
  for (double v : a_hi) A_hi += v;
  if (!(A_lo > 0.0) || !(A_hi > 0.0)) return out;
  out.end_area = A_hi;

  TissueState state = make_rest_state(model);
  const std::size_t n = model.node_rest_pos.size();
  for (std::size_t i = 0; i < n; ++i) {
    state.external_force[i] = Vec3{};
    state.external_force[i][axis] = force * (a_hi[i] / A_hi - a_lo[i] / A_lo);
  }
  double kmean = 0.0;
  for (double k : model.spring_stiffness) kmean += k;
  kmean /= static_cast<double>(std::max<std::size_t>(1, model.spring_stiffness.size()));
  std::vector<Attachment> anchors(n);
  for (std::size_t i = 0; i < n; ++i) {
    anchors[i].node = static_cast<std::int32_t>(i);
    anchors[i].anchor = model.node_rest_pos[i];
    anchors[i].stiffness = 1e-7 * kmean;
  }
  StepInputs inputs;
  inputs.gravity = Vec3{};
  inputs.attachments = anchors;
  StaticSolveSettings settings;
  settings.relative_tolerance = 1e-11;
  const StaticSolveReport rep = solve_static(model, state, inputs, settings);
  out.iterations = rep.iterations;
  if (!rep.converged) return out;

  double u_lo = 0.0, u_hi = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    const double u = state.pos[i][axis] - model.node_rest_pos[i][axis];
    u_lo += a_lo[i] * u;
    u_hi += a_hi[i] * u;
  }
  const double dL = u_hi / A_hi - u_lo / A_lo;
  out.stiffness = force / dL;

  // Middle third: fit the axial and both lateral displacement gradients.
  const int lat[2] = {axis == 0 ? 1 : 0, axis == 2 ? 1 : 2};
  std::vector<double> xa, ua, xl[2], ul[2];
  const double len = hi[axis] - lo[axis];
  for (std::size_t i = 0; i < n; ++i) {
    const Vec3& p = model.node_rest_pos[i];
    if (p[axis] < lo[axis] + len / 3.0 || p[axis] > hi[axis] - len / 3.0) continue;
    xa.push_back(p[axis]);
    ua.push_back(state.pos[i][axis] - p[axis]);
    for (int l = 0; l < 2; ++l) {
      xl[l].push_back(p[lat[l]]);
      ul[l].push_back(state.pos[i][lat[l]] - p[lat[l]]);
    }
  }
  if (xa.size() < 4) return out;
  const double ea = slope(xa, ua);
  for (int l = 0; l < 2; ++l) out.nu_lateral[l] = -slope(xl[l], ul[l]) / ea;
  out.ok = std::isfinite(out.stiffness);
  return out;
}

TorsionResult torsion_static(const TissueModel& model, double angle) {
  TorsionResult out;
  Vec3 lo, hi;
  bounds(model, &lo, &hi);
  const double tol = 1e-6 * norm(hi - lo);
  const double cx = 0.5 * (lo.x + hi.x), cy = 0.5 * (lo.y + hi.y);
  TissueModel m = model;
  TissueState state = make_rest_state(m);
  const double c = std::cos(angle), s = std::sin(angle);
  std::vector<std::size_t> top;
  for (std::size_t i = 0; i < m.node_rest_pos.size(); ++i) {
    const Vec3& p = m.node_rest_pos[i];
    if (std::abs(p.z - lo.z) <= tol) {
      m.node_kind[i] = NodeKind::kPinned;
    } else if (std::abs(p.z - hi.z) <= tol) {
      m.node_kind[i] = NodeKind::kKinematic;
      const double x = p.x - cx, y = p.y - cy;
      state.pos[i] = {cx + c * x - s * y, cy + s * x + c * y, p.z};
      top.push_back(i);
    }
  }
  if (top.empty()) return out;
  StepInputs inputs;
  inputs.gravity = Vec3{};
  StaticSolveSettings settings;
  settings.relative_tolerance = 1e-11;
  const StaticSolveReport rep = solve_static(m, state, inputs, settings);
  out.iterations = rep.iterations;
  if (!rep.converged) return out;
  std::vector<Vec3> force(m.node_rest_pos.size());
  const std::vector<Vec3> vel(m.node_rest_pos.size());
  compute_forces(m, state.pos, vel, state.external_force, inputs, force);
  // The support applies minus the spring force on each kinematic node; torque about the axis.
  double torque = 0.0;
  for (std::size_t i : top) {
    const double x = state.pos[i].x - cx, y = state.pos[i].y - cy;
    torque -= x * force[i].y - y * force[i].x;
  }
  out.torque = torque;
  out.twist_rate = angle / (hi.z - lo.z);
  out.ok = std::isfinite(torque);
  return out;
}

Result<TissueModel> jittered_bcc(int n, double h, double jitter, unsigned seed) {
  BccLatticeDef def;
  def.nx = def.ny = def.nz = n;
  def.spacing = h;
  auto built = build_bcc_lattice(def);
  if (!built) return built.error();
  const TissueModel& bcc = built.value();
  std::vector<bool> surface(bcc.node_rest_pos.size(), false);
  for (const auto& t : bcc.surface_triangles)
    for (int c = 0; c < 3; ++c) surface[static_cast<std::size_t>(t.v[c])] = true;
  std::mt19937 rng(seed);
  std::vector<Vec3> nodes = bcc.node_rest_pos;
  for (std::size_t i = 0; i < nodes.size(); ++i) {
    for (int a = 0; a < 3; ++a) {
      // Uniform in [-1, 1) from the raw 32-bit draw (portable, unlike the std distributions).
      const double r = static_cast<double>(rng()) / 2147483648.0 - 1.0;
      if (!surface[i]) nodes[i][a] += jitter * h * r;
    }
  }
  auto mesh = build_tet_mesh(nodes, bcc.tetrahedra, "jittered bcc");
  if (!mesh) return mesh.error();
  mesh->name = "jittered bcc " + std::to_string(n) + "^3 j=" + std::to_string(jitter);
  return mesh;
}

Result<TissueModel> load_asset_tets(const std::string& relative) {
  return load_gmsh_model(asset_path(relative));
}


}  // namespace trocar::bench::thesis3d
