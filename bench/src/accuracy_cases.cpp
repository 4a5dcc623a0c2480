// Cases of the accuracy study on structured tet meshes (identical input for every model).
//
// Material for all solid cases: soft tissue, E = 10 kPa, nu = 0.3, rho = 1000 kg/m^3. Loads are
// small (strains ~0.1 %) so the linear-elastic references apply.
#include <cmath>
#include <functional>
#include <memory>

#include "accuracy.h"

namespace trocar::bench::accuracy {

namespace {

constexpr double kE = 1e4, kNu = 0.3, kRho = 1000.0;

Material tissue() {
  Material m;
  m.name = "tissue-10kPa";
  m.young_modulus = kE;
  m.poisson_ratio = kNu;
  m.density = kRho;
  return m;
}

bool near(double a, double b) { return std::abs(a - b) <= 1e-9 * (1.0 + std::abs(b)); }

std::vector<std::int32_t> nodes_where(const TetMesh& m, int axis, double v) {
  std::vector<std::int32_t> out;
  for (std::size_t i = 0; i < m.nodes.size(); ++i)
    if (near(m.nodes[i][axis], v)) out.push_back(static_cast<std::int32_t>(i));
  return out;
}

// Nodal forces of a traction field on the boundary faces lying on plane axis = v (lumped area/3,
// the consistent load of linear elements); traction(c) gets the face centroid.
template <typename Fn>
std::vector<Vec3> traction_load(const TetMesh& mesh, const Material& mat, int axis, double v, Fn traction) {
  auto fm = build_fem_model(mesh.nodes, mesh.tets, mat, {}, "load");
  FemLoads loads;
  if (fm) {
    for (const Triangle& t : fm->surface_triangles) {
      if (!near(mesh.nodes[t.v[0]][axis], v) || !near(mesh.nodes[t.v[1]][axis], v) ||
          !near(mesh.nodes[t.v[2]][axis], v)) continue;
      const Vec3 c = (mesh.nodes[t.v[0]] + mesh.nodes[t.v[1]] + mesh.nodes[t.v[2]]) / 3.0;
      loads.tractions.push_back({t, traction(c), 0.0});
    }
    return fem_load_vector(*fm, loads);
  }
  return std::vector<Vec3>(mesh.nodes.size());
}

// The same traction on the 6-node faces of a T10 model, integrated with the exact field.
template <typename Fn>
std::function<std::vector<Vec3>(const FemModel&)> quadratic_traction(int axis, double v,
                                                                     Fn traction) {
  return [axis, v, traction](const FemModel& m) {
    std::vector<Vec3> f(m.node_rest_pos.size());
    for (const Triangle& t : m.surface_triangles) {
      if (!near(m.node_rest_pos[t.v[0]][axis], v) || !near(m.node_rest_pos[t.v[1]][axis], v) ||
          !near(m.node_rest_pos[t.v[2]][axis], v))
        continue;
      fem_add_face_load(
          m, t, [&](const Vec3& x, const Vec3&) { return traction(x); }, f);
    }
    return f;
  };
}

double mean_disp(const std::vector<Vec3>& pos, const TetMesh& m, const std::vector<std::int32_t>& ids, int axis) {
  double s = 0.0;
  for (std::int32_t i : ids) s += pos[i][axis] - m.nodes[i][axis];
  return ids.empty() ? 0.0 : s / static_cast<double>(ids.size());
}

}  // namespace

Problem cantilever_problem(int n) {
  const double L = 0.1, b = 0.01, h = 0.01, F = 1e-5;  // N: tip deflection ~0.4 mm = L/250
  Problem p;
  p.case_name = "cantilever";
  p.level = n;
  p.spacing = h / n;
  p.material = tissue();
  p.mesh = build_box_tets(L, b, h, 10 * n, n, n);
  p.pinned = nodes_where(p.mesh, 0, 0.0);
  p.load = traction_load(p.mesh, p.material, 0, L, [&](const Vec3&) { return Vec3(0, 0, -F / (b * h)); });
  p.quadratic_load =
      quadratic_traction(0, L, [=](const Vec3&) { return Vec3(0, 0, -F / (b * h)); });
  const auto tip = nodes_where(p.mesh, 0, L);
  auto mesh = std::make_shared<const TetMesh>(p.mesh);
  p.observe = [tip, mesh](std::size_t, const std::vector<Vec3>& pos, const std::vector<Vec3>&, std::vector<double>* out) {
    out->push_back(-mean_disp(pos, *mesh, tip, 2));
  };
  const double I = b * h * h * h / 12.0, A = b * h, G = kE / (2.0 * (1.0 + kNu));
  const double kappa = 10.0 * (1.0 + kNu) / (12.0 + 11.0 * kNu);
  p.reference = {F * L * L * L / (3.0 * kE * I) + F * L / (kappa * G * A)};
  p.quantity = "tip deflection m";
  p.reference_name = "Timoshenko beam (Cowper kappa)";
  return p;
}

Problem tension_problem(int n) {
  const double L = 0.03, W = 0.01, sigma = 10.0;  // Pa: 0.1 % strain
  Problem p;
  p.case_name = "tension";
  p.level = n;
  p.spacing = W / (2 * n);
  p.material = tissue();
  p.mesh = build_box_tets(L, W, W, 6 * n, 2 * n, 2 * n);
  p.pinned = nodes_where(p.mesh, 0, 0.0);
  p.load = traction_load(p.mesh, p.material, 0, L, [&](const Vec3&) { return Vec3(sigma, 0, 0); });
  p.quadratic_load = quadratic_traction(0, L, [=](const Vec3&) { return Vec3(sigma, 0, 0); });
  // Saint-Venant region: axial strain between x = L/3 and 2L/3, width change at x = L/2.
  std::vector<std::int32_t> x1, x2, y0, y1;
  for (std::size_t i = 0; i < p.mesh.nodes.size(); ++i) {
    const Vec3& X = p.mesh.nodes[i];
    const auto id = static_cast<std::int32_t>(i);
    if (near(X.x, L / 3)) x1.push_back(id);
    if (near(X.x, 2 * L / 3)) x2.push_back(id);
    if (near(X.x, L / 2) && near(X.y, 0.0)) y0.push_back(id);
    if (near(X.x, L / 2) && near(X.y, W)) y1.push_back(id);
  }
  auto mesh = std::make_shared<const TetMesh>(p.mesh);
  p.observe = [=](std::size_t, const std::vector<Vec3>& pos, const std::vector<Vec3>&, std::vector<double>* out) {
    const double eps = (mean_disp(pos, *mesh, x2, 0) - mean_disp(pos, *mesh, x1, 0)) / (L / 3);
    const double lat = (mean_disp(pos, *mesh, y1, 1) - mean_disp(pos, *mesh, y0, 1)) / W;
    out->push_back(sigma / eps);
    out->push_back(-lat / eps);
  };
  p.reference = {kE, kNu};
  p.quantity = "E_eff Pa; nu_eff";
  p.reference_name = "input E and nu (uniaxial stress)";
  return p;
}

Problem torsion_problem(int l) {
  const double R = 0.005, L = 0.015, pi = std::acos(-1.0), J = pi * R * R * R * R / 2.0;
  const double G = kE / (2.0 * (1.0 + kNu));
  const double phi = 0.01;                 // rad, target twist
  const double T = phi * G * J / L;        // N m
  Problem p;
  p.case_name = "torsion";
  p.level = l;
  p.spacing = R / l;
  p.material = tissue();
  p.mesh = build_cylinder_tets(R, L, l, 8 * l, 2 * l + 1);
  p.pinned = nodes_where(p.mesh, 2, 0.0);
  p.load = traction_load(p.mesh, p.material, 2, L, [&](const Vec3& c) { return Vec3(-c.y, c.x, 0.0) * (T / J); });
  // T10: mantle mid-edge nodes on the true circle (curved isoparametric elements; straight ones
  // would model the inscribed polygon, whose J is 1-5 % smaller at these resolutions)
  p.quadratic_options.place_boundary_midnode = [R](const Vec3& mid, const Vec3& a, const Vec3& b) {
    auto on_mantle = [R](const Vec3& q) { return std::abs(std::hypot(q.x, q.y) - R) < 1e-9 * R; };
    if (!on_mantle(a) || !on_mantle(b)) return mid;
    const double r = std::hypot(mid.x, mid.y);
    return Vec3(mid.x * R / r, mid.y * R / r, mid.z);
  };
  p.quadratic_load =
      quadratic_traction(2, L, [=](const Vec3& x) { return Vec3(-x.y, x.x, 0.0) * (T / J); });
  std::vector<std::int32_t> top;
  for (std::int32_t i : nodes_where(p.mesh, 2, L)) {
    if (p.mesh.nodes[i].x * p.mesh.nodes[i].x + p.mesh.nodes[i].y * p.mesh.nodes[i].y > 1e-14) top.push_back(i);
  }
  auto mesh = std::make_shared<const TetMesh>(p.mesh);
  p.observe = [top, mesh](std::size_t, const std::vector<Vec3>& pos, const std::vector<Vec3>&, std::vector<double>* out) {
    double s = 0.0;
    for (std::int32_t i : top) {
      const Vec3 X = mesh->nodes[i];
      const Vec3 x = pos[i];
      // exact rotation angle of the node about the axis (valid for any twist)
      s += std::atan2(X.x * x.y - X.y * x.x, X.x * x.x + X.y * x.y);
    }
    out->push_back(s / static_cast<double>(top.size()));
  };
  p.reference = {phi};
  p.quantity = "end twist rad";
  p.reference_name = "T L / (G J), circular shaft";
  return p;
}

Problem indentation_problem(int n) {
  const double W = 0.02, H = 0.01, R = 0.005;  // block 20 x 20 x 10 mm, tip radius 5 mm
  const double depths[] = {0.5e-3, 1.0e-3, 1.5e-3, 2.0e-3};
  Problem p;
  p.case_name = "indentation";
  p.level = n;
  const int nx = 4 + 2 * n;
  p.spacing = W / nx;
  p.material = tissue();
  p.mesh = build_box_tets(W, W, H, nx, nx, nx / 2);
  p.pinned = nodes_where(p.mesh, 2, 0.0);
  p.load.assign(p.mesh.nodes.size(), Vec3{});
  // Sticking contact: every top node under the sphere is moved down onto the
  // sphere surface (x, y held). The same rule for every model and resolution; T10 models apply it
  // to their mid-edge top nodes too.
  auto sphere_stages = [=](const std::vector<Vec3>& nodes) {
    std::vector<Stage> stages;
    for (double d : depths) {
      Stage stage;
      for (std::size_t i = 0; i < nodes.size(); ++i) {
        const Vec3 X = nodes[i];
        if (!near(X.z, H)) continue;
        const double r2 = (X.x - W / 2) * (X.x - W / 2) + (X.y - W / 2) * (X.y - W / 2);
        if (r2 >= R * R) continue;
        const double pen = d - (R - std::sqrt(R * R - r2));
        if (pen > 0) stage.push_back({static_cast<std::int32_t>(i), Vec3(X.x, X.y, H - pen)});
      }
      stages.push_back(stage);
    }
    return stages;
  };
  auto tool_force = [](std::vector<Stage> stages) -> ObserveFn {
    return [stages](std::size_t k, const std::vector<Vec3>&, const std::vector<Vec3>& f,
                    std::vector<double>* out) {
      double F = 0.0;
      for (const auto& [i, x] : stages[k]) F += f[i].z;  // the body pushes the nodes up: tool force
      out->push_back(F);
    };
  };
  p.stages = sphere_stages(p.mesh.nodes);
  p.observe = tool_force(p.stages);
  p.quadratic_contact = [sphere_stages, tool_force](const FemModel& m, std::vector<Stage>* stages,
                                                    ObserveFn* observe) {
    *stages = sphere_stages(m.node_rest_pos);
    *observe = tool_force(*stages);
  };
  p.norm = ErrorNorm::kRelativeL2;
  p.quantity = "tool force N at depths 0.5/1.0/1.5/2.0 mm";
  p.reference_name = "fem-linear on the finest mesh";
  return p;
}

}  // namespace trocar::bench::accuracy
