// Quadratic (10-node isoparametric) tetrahedra of the reference FEM: construction, HRZ mass,
// consistent face loads on 6-node faces, curved geometry, corotational invariance, dynamics, and
// bad input. The analytic convergence cases (patch test, cantilever, torsion) for both element
// orders are in fem_analytic_test.cpp.
#include <catch2/catch.hpp>
#include <cmath>

#include "fem_test_util.h"
#include "trocar/fem.h"

using namespace trocar;
using fem_test::faces_on;
using fem_test::material;
using fem_test::nodes_on;

namespace {

const double kPi = std::acos(-1.0);

// Places the mid-edge nodes of mantle edges of a cylinder of radius R on the circle.
FemQuadraticOptions on_circle(double R) {
  FemQuadraticOptions opt;
  opt.place_boundary_midnode = [R](const Vec3& mid, const Vec3& a, const Vec3& b) {
    auto on_mantle = [R](const Vec3& p) { return std::abs(std::hypot(p.x, p.y) - R) < 1e-9 * R; };
    if (!on_mantle(a) || !on_mantle(b)) return mid;
    const double r = std::hypot(mid.x, mid.y);
    return Vec3(mid.x * R / r, mid.y * R / r, mid.z);
  };
  return opt;
}

double total_mass(const FemModel& m) {
  double s = 0.0;
  for (double x : m.node_mass) s += x;
  return s;
}

double total_volume(const FemModel& m) {
  double s = 0.0;
  for (double v : m.tet_volume) s += v;
  return s;
}

}  // namespace

TEST_CASE("fem10: the builder adds one shared mid-edge node per edge and keeps corner numbering",
          "[fem]") {
  const TetMesh mesh = build_box_tets(0.02, 0.01, 0.01, 2, 1, 1);
  auto m = build_fem_model_quadratic(mesh.nodes, mesh.tets, material(1e4, 0.3),
                                     nodes_on(mesh, 0, 0.0), "box");
  REQUIRE(m.ok());
  CHECK(m->element_order == FemElementOrder::kQuadratic);
  CHECK(m->element_node_count() == 10);
  // Euler: a 2x1x1 Kuhn box has 3*2*2 = 12 corner nodes and 12 tets; the edge count is the number
  // of appended nodes, and every edge appears once in edge_nodes
  CHECK(m->tet_count() == 12);
  CHECK(m->node_count() == static_cast<std::int32_t>(mesh.nodes.size() + m->edge_nodes.size()));
  for (std::size_t i = 0; i < mesh.nodes.size(); ++i) CHECK(m->node_rest_pos[i] == mesh.nodes[i]);
  for (const FemEdgeNode& e : m->edge_nodes) {
    CHECK(e.a < e.b);
    CHECK(fem_mid_edge_node(*m, e.b, e.a) == e.mid);
    CHECK(norm(m->node_rest_pos[e.mid] - (mesh.nodes[e.a] + mesh.nodes[e.b]) * 0.5) < 1e-15);
  }
  CHECK(fem_mid_edge_node(*m, 0, static_cast<std::int32_t>(mesh.nodes.size()) - 1) ==
        -1);  // no such edge
  // the clamp face x = 0 holds its corners and its mid-edge nodes, nothing else
  for (std::int32_t i = 0; i < m->node_count(); ++i) {
    const bool on_clamp = std::abs(m->node_rest_pos[i].x) < 1e-12;
    CHECK((m->node_kind[i] == NodeKind::kPinned) == on_clamp);
  }
  CHECK(total_volume(*m) == Approx(0.02 * 0.01 * 0.01).epsilon(1e-12));
  CHECK(fem_model_bytes(*m) > m->tet10_stiffness.size() * 900 * sizeof(double));
  // linear models carry none of the T10 arrays
  auto lin = build_fem_model(mesh.nodes, mesh.tets, material(1e4, 0.3), {}, "box");
  REQUIRE(lin.ok());
  CHECK(lin->element_order == FemElementOrder::kLinear);
  CHECK(lin->tet10.empty());
  CHECK(fem_mid_edge_node(*lin, 0, 1) == -1);
}

TEST_CASE("fem10: HRZ lumped mass is positive and exact in total", "[fem]") {
  // Straight T10: the consistent-mass diagonal is rho V (1/70 corner, 8/105 mid-edge); HRZ scales
  // it to the element mass: 1/36 per corner, 4/27 per mid-edge node. (Row-sum lumping would give
  // the corners -1/20 of the element mass.)
  const std::vector<Vec3> nodes = {{0, 0, 0}, {0.01, 0, 0}, {0, 0.01, 0}, {0, 0, 0.01}};
  auto one = build_fem_model_quadratic(nodes, {Tetrahedron{{0, 1, 2, 3}}},
                                       material(1e4, 0.3, 1000.0), {}, "one");
  REQUIRE(one.ok());
  const double M = 1000.0 * 1e-6 / 6.0;
  for (int k = 0; k < 4; ++k) CHECK(one->node_mass[k] == Approx(M / 36.0).epsilon(1e-12));
  for (int k = 4; k < 10; ++k) CHECK(one->node_mass[k] == Approx(4.0 * M / 27.0).epsilon(1e-12));
  // curved cylinder: every mass positive, total = rho * isoparametric volume ~ rho pi R^2 L
  const double R = 0.005, L = 0.015;
  const TetMesh cyl = build_cylinder_tets(R, L, 2, 12, 3);
  auto m = build_fem_model_quadratic(cyl.nodes, cyl.tets, material(1e4, 0.3, 1000.0), {}, "cyl",
                                     on_circle(R));
  REQUIRE(m.ok());
  for (double x : m->node_mass) CHECK(x > 0.0);
  CHECK(total_mass(*m) == Approx(1000.0 * total_volume(*m)).epsilon(1e-12));
  // the curved volume is O(h^4) close to the cylinder; the inscribed 12-gon misses 4.5 %
  const double exact = kPi * R * R * L;
  CHECK(std::abs(total_volume(*m) - exact) / exact < 2e-4);
  auto straight = build_fem_model_quadratic(cyl.nodes, cyl.tets, material(1e4, 0.3), {}, "cyl");
  REQUIRE(straight.ok());
  CHECK(total_volume(*straight) / exact ==
        Approx(std::sin(2 * kPi / 12) / (2 * kPi / 12)).epsilon(1e-12));
  // gravity: the total load is m g
  FemLoads g;
  g.body_acceleration = Vec3(0, 0, -9.81);
  Vec3 total;
  for (const Vec3& f : fem_load_vector(*m, g)) total += f;
  CHECK(total.z == Approx(-9.81 * total_mass(*m)).epsilon(1e-12));
}

TEST_CASE("fem10: face loads are integrated consistently on 6-node faces", "[fem]") {
  const TetMesh mesh = build_box_tets(0.02, 0.01, 0.01, 2, 2, 2);
  auto m = build_fem_model_quadratic(mesh.nodes, mesh.tets, material(1e4, 0.3), {}, "box");
  REQUIRE(m.ok());
  // uniform traction on the flat face x = L: corners get exactly nothing, each mid-edge node A/3
  // of every face it belongs to (the row sums of the 6-node triangle's load vector)
  FemLoads loads;
  const auto faces = faces_on(*m, 0, 0.02);
  REQUIRE(faces.size() == 8);
  for (const Triangle& t : faces) loads.tractions.push_back({t, Vec3(0, 0, -100.0), 0.0});
  const std::vector<Vec3> f = fem_load_vector(*m, loads);
  Vec3 total;
  for (const Vec3& v : f) total += v;
  CHECK(total.z == Approx(-100.0 * 1e-4).epsilon(1e-12));
  for (std::size_t i = 0; i < mesh.nodes.size(); ++i) CHECK(norm(f[i]) < 1e-15 * std::abs(total.z));
  const double third = -100.0 * (1e-4 / 8.0) / 3.0;  // traction * face area / 3
  const std::int32_t centre = fem_mid_edge_node(*m, faces[0].v[0], faces[0].v[1]);
  REQUIRE(centre >= 0);
  int faces_of_centre = 0;
  for (const Triangle& t : faces)
    for (int k = 0; k < 3; ++k)
      if (fem_mid_edge_node(*m, t.v[k], t.v[(k + 1) % 3]) == centre) ++faces_of_centre;
  CHECK(f[centre].z == Approx(faces_of_centre * third).epsilon(1e-12));

  // uniform pressure on the whole closed, curved surface of a shaft sums to zero force: n dA of a
  // quadratic face is a degree-2 polynomial, which the 7-point rule integrates exactly
  const double R = 0.005;
  const TetMesh cyl = build_cylinder_tets(R, 0.015, 2, 12, 2);
  auto c =
      build_fem_model_quadratic(cyl.nodes, cyl.tets, material(1e4, 0.3), {}, "cyl", on_circle(R));
  REQUIRE(c.ok());
  FemLoads p;
  for (const Triangle& t : c->surface_triangles) p.tractions.push_back({t, Vec3{}, 1000.0});
  Vec3 sum;
  double push = 0.0;
  const std::vector<Vec3> fp = fem_load_vector(*c, p);
  for (std::int32_t i = 0; i < c->node_count(); ++i) {
    sum += fp[i];
    push += dot(fp[i], c->node_rest_pos[i]);  // = -p * 3 V for a uniform inward pressure
  }
  CHECK(norm(sum) < 1e-12 * 1000.0 * R * R);
  CHECK(push == Approx(-1000.0 * 3.0 * total_volume(*c)).epsilon(1e-10));
  // the pressure on the end face is p times the curved disc's area (O(h^4) close to pi R^2)
  FemLoads top;
  for (const Triangle& t : faces_on(*c, 2, 0.015)) top.tractions.push_back({t, Vec3{}, 1000.0});
  Vec3 ft;
  for (const Vec3& v : fem_load_vector(*c, top)) ft += v;
  CHECK(-ft.z / 1000.0 == Approx(kPi * R * R).epsilon(2e-4));
}

TEST_CASE("fem10: corotational forces vanish under rigid rotation of curved elements", "[fem]") {
  const double R = 0.005;
  const TetMesh cyl = build_cylinder_tets(R, 0.015, 2, 12, 2);
  auto m =
      build_fem_model_quadratic(cyl.nodes, cyl.tets, material(1e4, 0.3), {}, "rigid", on_circle(R));
  REQUIRE(m.ok());
  // rotation by 0.9 rad about the axis (1, 2, 2)/3, plus a translation
  const double a = 0.9, ax = 1.0 / 3, ay = 2.0 / 3, az = 2.0 / 3, c = std::cos(a), s = std::sin(a);
  std::vector<Vec3> pos(m->node_rest_pos.size()), f(pos.size());
  for (std::size_t i = 0; i < pos.size(); ++i) {
    const Vec3 p = m->node_rest_pos[i];
    const Vec3 k(ax, ay, az);
    pos[i] =
        p * c + cross(k, p) * s + k * (dot(k, p) * (1 - c)) + Vec3(0.1, -0.2, 0.3);  // Rodrigues
  }
  fem_elastic_forces(*m, FemFormulation::kCorotational, pos, f);
  double fc = 0;
  for (const Vec3& v : f) fc = std::max(fc, norm(v));
  fem_elastic_forces(*m, FemFormulation::kLinear, pos, f);
  double fl = 0;
  for (const Vec3& v : f) fl = std::max(fl, norm(v));
  INFO("corotational " << fc << " linear " << fl);
  CHECK(fl > 1e-3);
  CHECK(fc < 1e-9 * fl);
  CHECK(fem_strain_energy(*m, FemFormulation::kCorotational, pos) <
        1e-16 * fem_strain_energy(*m, FemFormulation::kLinear, pos));
  CHECK(fem_inverted_count(*m, pos) == 0);
}

TEST_CASE("fem10: static Cholesky, static CG and corotational agree", "[fem]") {
  const double L = 0.05, b = 0.01, h = 0.01, E = 1e4, F = 1e-5;
  const TetMesh mesh = build_box_tets(L, b, h, 5, 1, 1);
  auto m = build_fem_model_quadratic(mesh.nodes, mesh.tets, material(E, 0.3),
                                     nodes_on(mesh, 0, 0.0), "beam");
  REQUIRE(m.ok());
  FemLoads loads;
  for (const Triangle& t : faces_on(*m, 0, L))
    loads.tractions.push_back({t, Vec3(0, 0, -F / (b * h)), 0.0});
  FemState a = make_fem_rest_state(*m), c = a, r = a;
  FemStaticSettings sa;
  REQUIRE(fem_solve_static(*m, a, loads, sa).converged);
  FemStaticSettings sc;
  sc.linear_solver = LinearSolver::kConjugateGradient;
  sc.max_cg_iterations = 20000;
  sc.cg_tolerance = 1e-13;
  REQUIRE(fem_solve_static(*m, c, loads, sc).converged);
  FemStaticSettings sr;
  sr.formulation = FemFormulation::kCorotational;
  const FemStaticReport rep = fem_solve_static(*m, r, loads, sr);
  REQUIRE(rep.converged);
  CHECK(rep.iterations > 1);
  CHECK(rep.inverted_elements == 0);
  double wa = 0, wc = 0, wr = 0;
  for (std::int32_t i : fem_test::model_nodes_on(*m, 0, L)) {
    wa += a.pos[i].z - m->node_rest_pos[i].z;
    wc += c.pos[i].z - m->node_rest_pos[i].z;
    wr += r.pos[i].z - m->node_rest_pos[i].z;
  }
  CHECK(wa < 0.0);
  CHECK(wc == Approx(wa).epsilon(1e-7));
  CHECK(wr == Approx(wa).epsilon(5e-3));  // deflection L/400: corotational differs at O(rotation^2)
  // the static residual force of the linear solve is at round-off on the free nodes
  std::vector<Vec3> fel(a.pos.size());
  fem_elastic_forces(*m, FemFormulation::kLinear, a.pos, fel);
  const std::vector<Vec3> fext = fem_load_vector(*m, loads);
  double res = 0, load = 0;
  for (std::int32_t i = 0; i < m->node_count(); ++i) {
    if (m->node_kind[i] != NodeKind::kFree) continue;
    res = std::max(res, norm(fel[i] + fext[i]));
    load = std::max(load, norm(fext[i]));
  }
  CHECK(res < 1e-8 * load);
}

TEST_CASE("fem10: implicit Euler vibrates at the beam frequency and never gains energy", "[fem]") {
  // nu = 0 cantilever, L/h = 10, released from its static deflection under an end load. Linear
  // backward Euler on M x'' + K x = 0 loses exactly (dv^T M dv + dx^T K dx) / 2 per step, so the
  // energy must fall monotonically; the first-mode period must match the beam's.
  const double L = 0.1, b = 0.01, h = 0.01, E = 1e5, rho = 1000.0, F = 1e-3;
  const TetMesh mesh = build_box_tets(L, b, h, 10, 1, 1);
  for (FemFormulation form : {FemFormulation::kLinear, FemFormulation::kCorotational}) {
    auto m = build_fem_model_quadratic(mesh.nodes, mesh.tets, material(E, 0.0, rho),
                                       nodes_on(mesh, 0, 0.0), "beam");
    REQUIRE(m.ok());
    FemLoads loads;
    for (const Triangle& t : faces_on(*m, 0, L))
      loads.tractions.push_back({t, Vec3(0, 0, -F / (b * h)), 0.0});
    FemState s = make_fem_rest_state(*m);
    FemStaticSettings ss;
    ss.formulation = form;
    REQUIRE(fem_solve_static(*m, s, loads, ss).converged);
    auto energy = [&](const FemState& st) {
      double k = 0.0;
      for (std::int32_t i = 0; i < m->node_count(); ++i)
        k += 0.5 * m->node_mass[i] * dot(st.vel[i], st.vel[i]);
      return k + fem_strain_energy(*m, form, st.pos);
    };
    const std::int32_t tip = static_cast<std::int32_t>(mesh.nodes.size()) - 1;
    FemWorkspace ws;
    FemStepSettings st;
    st.formulation = form;
    st.dt = 1e-3;
    const double e0 = energy(s);
    double e_prev = e0, max_rise = 0.0;
    double w_prev = s.pos[tip].z - mesh.nodes[tip].z;
    std::vector<double> crossings;
    for (int k = 1; k <= 1400; ++k) {
      REQUIRE(fem_step(*m, s, {}, st, ws).flags == kStepOk);
      const double e = energy(s);
      max_rise = std::max(max_rise, (e - e_prev) / e0);
      e_prev = e;
      const double w = s.pos[tip].z - mesh.nodes[tip].z;
      if ((w > 0) != (w_prev > 0)) crossings.push_back(st.dt * (k - 1 + w_prev / (w_prev - w)));
      w_prev = w;
    }
    REQUIRE(crossings.size() >= 4);
    const double period =
        2.0 * (crossings.back() - crossings.front()) / static_cast<double>(crossings.size() - 1);
    const double I = b * h * h * h / 12.0, A = b * h;
    const double omega_eb = 1.8751 * 1.8751 * std::sqrt(E * I / (rho * A * L * L * L * L));
    INFO(fem_formulation_name(form)
         << " period " << period << " Euler-Bernoulli " << 2 * kPi / omega_eb << " energy ratio "
         << e_prev / e0 << " max rise " << max_rise);
    // Euler-Bernoulli ignores shear and rotary inertia (about -0.5 % in omega at L/h = 10) and the
    // backward-Euler period error is (omega dt)^2 / 3 ~ 3e-5: the period matches within 1.5 %
    CHECK(period == Approx(2 * kPi / omega_eb).epsilon(0.015));
    if (form == FemFormulation::kLinear) {
      CHECK(max_rise <= 1e-12);
    } else {
      CHECK(max_rise <= 1e-6);  // the warped tangent is not exactly the force derivative
    }
    // first-mode energy decays by (1 + (omega dt)^2)^-n (numerical damping of backward Euler);
    // higher modes decay faster, so the ratio lies a little below the first-mode prediction
    const double predicted = std::pow(1.0 + omega_eb * omega_eb * st.dt * st.dt, -1400.0);
    CHECK(e_prev / e0 < 1.02 * predicted);
    CHECK(e_prev / e0 > 0.85 * predicted);
  }
}

TEST_CASE("fem10: CG and Cholesky dynamic steps agree", "[fem]") {
  const TetMesh mesh = build_box_tets(0.03, 0.01, 0.01, 3, 1, 1);
  auto m = build_fem_model_quadratic(mesh.nodes, mesh.tets, material(5e4, 0.3),
                                     nodes_on(mesh, 0, 0.0), "beam");
  REQUIRE(m.ok());
  m->rayleigh_alpha = 5.0;
  FemLoads loads;
  loads.body_acceleration = Vec3(0, 0, -9.81);
  for (FemFormulation form : {FemFormulation::kLinear, FemFormulation::kCorotational}) {
    FemState a = make_fem_rest_state(*m), c = a;
    FemWorkspace wa, wc;
    FemStepSettings sa, sc;
    sa.formulation = sc.formulation = form;
    sc.linear_solver = LinearSolver::kConjugateGradient;
    sc.cg_tolerance = 1e-13;
    sc.max_cg_iterations = 5000;
    for (int k = 0; k < 20; ++k) {
      REQUIRE(fem_step(*m, a, loads, sa, wa).flags == kStepOk);
      REQUIRE(fem_step(*m, c, loads, sc, wc).flags == kStepOk);
    }
    const std::size_t tip = mesh.nodes.size() - 1;
    CHECK(a.pos[tip].z < mesh.nodes[tip].z);
    CHECK(c.pos[tip].z - mesh.nodes[tip].z ==
          Approx(a.pos[tip].z - mesh.nodes[tip].z).epsilon(1e-6));
  }
}

TEST_CASE("fem10: a crushed quadratic block stays finite and re-inflates", "[fem]") {
  const TetMesh mesh = build_box_tets(0.01, 0.01, 0.01, 2, 2, 2);
  auto m = build_fem_model_quadratic(mesh.nodes, mesh.tets, material(1e4, 0.3),
                                     nodes_on(mesh, 2, 0.0), "block");
  REQUIRE(m.ok());
  m->rayleigh_alpha = 30.0;
  FemState s = make_fem_rest_state(*m);
  for (std::size_t i = 0; i < s.pos.size(); ++i)
    s.pos[i].z = -0.5 * m->node_rest_pos[i].z;  // mirrored
  REQUIRE(fem_inverted_count(*m, s.pos) == m->tet_count());
  FemWorkspace ws;
  FemStepSettings st;
  st.dt = 1e-3;
  for (int k = 0; k < 3000; ++k) REQUIRE((fem_step(*m, s, {}, st, ws).flags & kStepNonFinite) == 0);
  CHECK(fem_inverted_count(*m, s.pos) == 0);
  double err = 0.0;
  for (std::size_t i = 0; i < s.pos.size(); ++i)
    err = std::max(err, norm(s.pos[i] - m->node_rest_pos[i]));
  CHECK(err < 1e-3);
}

TEST_CASE("fem10: bad input is an error naming the model", "[fem]") {
  const std::vector<Vec3> nodes = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
  const Material mat = material(1e4, 0.3);
  auto has_name = [](const auto& r, const char* name) {
    return !r.ok() && r.error().message().find(name) != std::string::npos;
  };
  CHECK(has_name(build_fem_model_quadratic(nodes, {Tetrahedron{{0, 1, 2, 7}}}, mat, {}, "idx"),
                 "idx"));
  const std::vector<Vec3> flat = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {1, 1, 0}};
  CHECK(has_name(build_fem_model_quadratic(flat, {Tetrahedron{{0, 1, 2, 3}}}, mat, {}, "flat"),
                 "flat"));
  CHECK(has_name(
      build_fem_model_quadratic(nodes, {Tetrahedron{{0, 1, 2, 3}}}, material(1e4, 0.5), {}, "mat"),
      "mat"));
  CHECK(has_name(build_fem_model_quadratic(nodes, {Tetrahedron{{0, 1, 2, 3}}}, mat, {9}, "fix"),
                 "fix"));
  FemQuadraticOptions nan_opt;
  nan_opt.place_boundary_midnode = [](const Vec3&, const Vec3&, const Vec3&) {
    return Vec3(NAN, 0, 0);
  };
  CHECK(has_name(
      build_fem_model_quadratic(nodes, {Tetrahedron{{0, 1, 2, 3}}}, mat, {}, "nan", nan_opt),
      "nan"));
  // a mid-edge node moved beyond its corner folds the element: det J < 0 at a quadrature point
  FemQuadraticOptions fold;
  fold.place_boundary_midnode = [](const Vec3& mid, const Vec3& a, const Vec3& b) {
    return (a.z == 0.0 && b.z == 1.0 && a.x == 0.0 && a.y == 0.0) ? Vec3(0, 0, -0.5) : mid;
  };
  auto folded =
      build_fem_model_quadratic(nodes, {Tetrahedron{{0, 1, 2, 3}}}, mat, {}, "folded", fold);
  REQUIRE_FALSE(folded.ok());
  CHECK(folded.error().message().find("folded") != std::string::npos);
  CHECK(folded.error().message().find("Jacobian") != std::string::npos);

  // explicit connectivity: the straight single T10
  std::vector<Vec3> n10 = nodes;
  const int kEdge[6][2] = {{0, 1}, {1, 2}, {2, 0}, {0, 3}, {1, 3}, {2, 3}};
  for (const auto& e : kEdge) n10.push_back((nodes[e[0]] + nodes[e[1]]) * 0.5);
  const std::array<std::int32_t, 10> good = {0, 1, 2, 3, 4, 5, 6, 7, 8, 9};
  auto ok = build_fem_model_t10(n10, {good}, mat, {}, "t10");
  REQUIRE(ok.ok());
  CHECK(ok->tet_volume[0] == Approx(1.0 / 6.0).epsilon(1e-12));
  // the mirrored ordering (corners 2 <-> 3, their edges with them) is repaired to the same element
  const std::array<std::int32_t, 10> mirrored = {0, 1, 3, 2, 4, 8, 7, 6, 5, 9};
  auto rep = build_fem_model_t10(n10, {mirrored}, mat, {}, "t10");
  REQUIRE(rep.ok());
  CHECK(rep->tet10[0] == good);
  CHECK(rep->tet_volume[0] == Approx(1.0 / 6.0).epsilon(1e-12));
  // two elements that disagree on the mid-edge node of their shared edge
  std::vector<Vec3> two = n10;
  two.push_back({1, 1, 1});
  for (int k = 0; k < 7; ++k) two.push_back({0.3 + 0.01 * k, 0.4, 0.5});  // placeholders
  const std::array<std::int32_t, 10> other = {1,  2,  3,  10, 11,
                                              12, 13, 14, 15, 16};  // edge 1-2 uses 11, not 5
  auto nc = build_fem_model_t10(two, {good, other}, mat, {}, "conform");
  REQUIRE_FALSE(nc.ok());
  CHECK(nc.error().message().find("conform") != std::string::npos);
  CHECK(
      has_name(build_fem_model_t10(n10, {{0, 1, 2, 3, 4, 5, 6, 7, 8, 99}}, mat, {}, "i10"), "i10"));

  // inversion at run time: a mid-edge node pushed through the opposite face
  std::vector<Vec3> pos = ok->node_rest_pos;
  CHECK(fem_inverted_count(*ok, pos) == 0);
  pos[7] = Vec3(0.3, 0.3, -1.0);  // mid-edge node of edge 0-3, far below the base
  CHECK(fem_inverted_count(*ok, pos) == 1);
}

