// 2D plate parameterization: dispatch, closed forms of Ch. 4 and 5, the naive and Van Gelder
// baselines, masses and the Ch. 6 condition evaluation. The Ch. 6 solver is in param_2d_ch6.cpp.
// See trocar/param_1d2d.h for the schemes.
//
// Erratum applied: (5.151) (and (5.102)) print k1 (+ 4 k2) = E h (2U^2 + h^2) / (8 (1-nu) U^2).
// Own check: the axisymmetric stretch condition (5.86) k1 + 4k2 + 2k3 = E h/(1-nu) and the
// isotropy condition (5.100) k1 + 4k2 - 2k3 = E h^3 / (2U^2 (1-nu)) add to
// 2 (k1 + 4k2) = E h (2U^2 + h^2) / (2 U^2 (1-nu)), i.e. denominator 4 (1-nu) U^2. With the
// printed 8 the sum k1 + 2k3 is E h (6U^2 - h^2) / (8 (1-nu) U^2) ~ 3/4 of E h/(1-nu), violating
// (5.86). "wang-ch5" uses /4, "wang-ch5-printed" /8.
#include <chrono>
#include <cmath>
#include <cstdint>
#include <sstream>
#include <unordered_map>

#include "param_2d_internal.h"
#include "param_common.h"
#include "trocar/param_1d2d.h"

namespace trocar {

namespace {

constexpr double kSqrt3 = 1.7320508075688772;
constexpr double kSqrt2 = 1.4142135623730951;

double plate_d(const Material& m) {
  const double h = m.thickness;
  return m.young_modulus * h * h * h / (12.0 * (1.0 - m.poisson_ratio * m.poisson_ratio));
}

// Lattice detection for the closed forms: the common structural length U, and whether the
// flexion (2U) and shear (sqrt2 U) springs have their lattice lengths. 0 if irregular.
struct LatticeInfo {
  double spacing = 0.0;
  bool has_shear = false;
  bool has_flexion = false;
};
LatticeInfo detect_lattice(const TissueModel& model) {
  LatticeInfo info;
  double u = 0.0;
  for (std::int32_t s = 0; s < model.spring_count(); ++s)
    if (model.spring_role[static_cast<size_t>(s)] == SpringRole::kStructural) {
      u = model.spring_rest_length[static_cast<size_t>(s)];
      break;
    }
  if (u <= 0.0) return info;
  for (std::int32_t s = 0; s < model.spring_count(); ++s) {
    const double l = model.spring_rest_length[static_cast<size_t>(s)];
    double want = u;
    switch (model.spring_role[static_cast<size_t>(s)]) {
      case SpringRole::kStructural: want = u; break;
      case SpringRole::kFlexion: want = 2.0 * u; info.has_flexion = true; break;
      case SpringRole::kShear: want = kSqrt2 * u; info.has_shear = true; break;
      default: return LatticeInfo{};
    }
    if (std::abs(l - want) > 1e-9 * want) return LatticeInfo{};
  }
  info.spacing = u;
  return info;
}

std::uint64_t edge_key(std::int32_t a, std::int32_t b) {
  if (a > b) std::swap(a, b);
  return (static_cast<std::uint64_t>(static_cast<std::uint32_t>(a)) << 32) |
         static_cast<std::uint32_t>(b);
}

double tri_area(const TissueModel& m, const Triangle& t) {
  const Vec3& p0 = m.node_rest_pos[static_cast<size_t>(t.v[0])];
  const Vec3& p1 = m.node_rest_pos[static_cast<size_t>(t.v[1])];
  const Vec3& p2 = m.node_rest_pos[static_cast<size_t>(t.v[2])];
  return 0.5 * std::abs((p1.x - p0.x) * (p2.y - p0.y) - (p2.x - p0.x) * (p1.y - p0.y));
}

}  // namespace

std::vector<double> node_areas_2d(const TissueModel& model) {
  std::vector<double> a(static_cast<size_t>(model.node_count()), 0.0);
  for (const Triangle& t : model.surface_triangles) {
    const double third = tri_area(model, t) / 3.0;
    for (int k = 0; k < 3; ++k) a[static_cast<size_t>(t.v[k])] += third;
  }
  return a;
}

int add_flexion_springs_2d(TissueModel& model) {
  // opposite vertices of every edge
  std::unordered_map<std::uint64_t, std::vector<std::int32_t>> opposite;
  opposite.reserve(model.surface_triangles.size() * 3);
  for (const Triangle& t : model.surface_triangles)
    for (int k = 0; k < 3; ++k)
      opposite[edge_key(t.v[k], t.v[(k + 1) % 3])].push_back(t.v[(k + 2) % 3]);
  std::unordered_map<std::uint64_t, char> existing;
  existing.reserve(static_cast<size_t>(model.spring_count()) * 2);
  for (const auto& e : model.spring_nodes) existing[edge_key(e.a, e.b)] = 1;
  int added = 0;
  std::unordered_map<std::uint64_t, char> done;  // edges already visited
  done.reserve(opposite.size());
  for (const Triangle& t : model.surface_triangles)  // deterministic order
    for (int k = 0; k < 3; ++k) {
      const std::uint64_t key = edge_key(t.v[k], t.v[(k + 1) % 3]);
      if (!done.emplace(key, 1).second) continue;
      const auto it = opposite.find(key);
      if (it == opposite.end() || it->second.size() != 2) continue;  // boundary edge
      const std::int32_t p = it->second[0], q = it->second[1];
      if (p == q || existing.count(edge_key(p, q))) continue;  // valence 3 / 4 rules
      existing[edge_key(p, q)] = 1;
      model.add_spring(p, q, 0.0, 0.0, 0.0, SpringRole::kFlexion);
      ++added;
    }
  model.conform_arrays();
  return added;
}

std::array<double, 10> preload_conditions_2d(const TissueModel& model, std::int32_t node,
                                             double bending_stiffness, double area) {
  const auto star = detail::node_star(model, node);
  return detail::preload_rows(star, model.spring_preload, bending_stiffness, area);
}

EquilateralCh6Preloads equilateral_ch6_preloads(double d, double a) {
  return {8.0 * kSqrt3 * d / (3.0 * a), -8.0 * d / (3.0 * a)};
}

RectangularCh5Constants rectangular_ch5_constants(const Material& m, double u, bool printed) {
  const double e = m.young_modulus, h = m.thickness, nu = m.poisson_ratio;
  RectangularCh5Constants c;
  c.p1 = e * h * h * h / (2.0 * (1.0 - nu) * u);          // (5.69)
  c.p2 = -e * h * h * h / (8.0 * (1.0 - nu) * u);         // (5.70)
  c.p3 = -kSqrt2 * e * h * h * h / (8.0 * (1.0 - nu) * u);  // (5.71)
  c.k3 = e * h * (2.0 * u * u - h * h) / (8.0 * (1.0 - nu) * u * u);  // (5.101)
  c.k1 = e * h * (2.0 * u * u + h * h) / ((printed ? 8.0 : 4.0) * (1.0 - nu) * u * u);  // (5.151)
  c.k2 = 0.0;
  return c;
}

Result<ParameterizationReport> parameterize_2d(TissueModel& model, const Material& material,
                                               Scheme scheme,
                                               const ParameterizationOptions& options) {
  const auto t0 = std::chrono::steady_clock::now();
  ParameterizationReport rep;
  rep.scheme = scheme_name(scheme);
  const std::string where = model.name.empty() ? std::string("model") : model.name;
  const double h = material.thickness;
  if (h <= 0.0) return make_error(material.name, "2D plate schemes need thickness > 0");
  if (model.surface_triangles.empty())
    return make_error(where, "2D schemes need the mesh triangles (surface_triangles)");
  const double e_mod = material.young_modulus, nu = material.poisson_ratio;
  const double d = plate_d(material);
  const std::int32_t ns0 = model.spring_count();
  for (std::int32_t s = 0; s < ns0; ++s) {
    model.spring_preload[static_cast<size_t>(s)] = 0.0;
    model.spring_stiffness[static_cast<size_t>(s)] = 0.0;
  }
  std::vector<double> area = node_areas_2d(model);

  switch (scheme) {
    case Scheme::kNaive: {
      double sum_u2 = 0.0, total = 0.0;
      for (double l : model.spring_rest_length) sum_u2 += l * l;
      for (double a : area) total += a;
      const double k = 3.0 * e_mod * h * total / sum_u2;
      for (auto& k_s : model.spring_stiffness) k_s = k;
      break;
    }
    case Scheme::kVanGelder: {
      std::unordered_map<std::uint64_t, double> edge_area;
      for (const Triangle& t : model.surface_triangles) {
        const double a = tri_area(model, t);
        for (int k = 0; k < 3; ++k) edge_area[edge_key(t.v[k], t.v[(k + 1) % 3])] += a;
      }
      for (std::int32_t s = 0; s < model.spring_count(); ++s) {
        const auto& e = model.spring_nodes[static_cast<size_t>(s)];
        const auto it = edge_area.find(edge_key(e.a, e.b));
        if (it == edge_area.end()) continue;  // not a mesh edge (flexion/shear): k = 0
        const double l = model.spring_rest_length[static_cast<size_t>(s)];
        model.spring_stiffness[static_cast<size_t>(s)] = e_mod * h * it->second / (l * l);
      }
      break;
    }
    case Scheme::kWangCh4:
    case Scheme::kWangCh5:
    case Scheme::kWangCh5Printed: {
      const LatticeInfo lat = detect_lattice(model);
      if (lat.spacing <= 0.0 || !lat.has_flexion)
        return make_error(where, std::string(rep.scheme) +
                                     " needs a structured mesh with flexion springs "
                                     "(build_equilateral or build_grid with flexion); use "
                                     "wang-ch6 for unstructured meshes");
      const double u = lat.spacing;
      if (lat.has_shear) {
        if (scheme == Scheme::kWangCh4)
          return make_error(where,
                            "wang-ch4 has no rectangular-mesh form (the text reports negative k); "
                            "use wang-ch5");
        const auto c = rectangular_ch5_constants(material, u, scheme == Scheme::kWangCh5Printed);
        if (c.k3 < 0.0)
          return make_error(where, "rectangular mesh spacing below h/sqrt(2) gives k3 < 0 "
                                   "(unstable); refine less or use a triangle mesh");
        for (std::int32_t s = 0; s < model.spring_count(); ++s) {
          const SpringRole r = model.spring_role[static_cast<size_t>(s)];
          const double p = r == SpringRole::kFlexion ? c.p2 : r == SpringRole::kShear ? c.p3 : c.p1;
          const double k = r == SpringRole::kFlexion ? c.k2 : r == SpringRole::kShear ? c.k3 : c.k1;
          model.spring_preload[static_cast<size_t>(s)] = p;
          model.spring_stiffness[static_cast<size_t>(s)] = k;
        }
      } else {
        if (scheme == Scheme::kWangCh5Printed)
          return make_error(where, "wang-ch5-printed differs from wang-ch5 only on rectangular "
                                   "grids ((5.151)); this is a triangle lattice");
        const double opd = (1.0 + nu) * d;
        const double p1 = 4.0 * kSqrt3 * opd / (3.0 * u), p2 = -p1 / 2.0;  // (5.114)-(5.115)
        double k1, k2;
        if (scheme == Scheme::kWangCh4) {
          k1 = 4.0 * kSqrt3 * opd / (3.0 * u * u);  // (4.59)
          k2 = kSqrt3 * opd / (6.0 * u * u);        // (4.61)
          rep.warnings.push_back("wang-ch4 Hooke constants match bending only: in-plane stiffness "
                                 "is far below the plate's (use wang-ch5 for stretch)");
        } else {
          k1 = kSqrt3 * e_mod * h / (3.0 * (1.0 - nu));  // (5.152)
          k2 = 0.0;
        }
        for (std::int32_t s = 0; s < model.spring_count(); ++s) {
          const bool flex = model.spring_role[static_cast<size_t>(s)] == SpringRole::kFlexion;
          model.spring_preload[static_cast<size_t>(s)] = flex ? p2 : p1;
          model.spring_stiffness[static_cast<size_t>(s)] = flex ? k2 : k1;
        }
      }
      break;
    }
    case Scheme::kWangCh6: {
      bool has_flexion = false;
      for (SpringRole r : model.spring_role) has_flexion |= r == SpringRole::kFlexion;
      if (!has_flexion) {
        const int added = add_flexion_springs_2d(model);
        rep.warnings.push_back("wang-ch6: added " + std::to_string(added) +
                               " flexion springs striding the interior edges");
      }
      auto it = detail::solve_ch6_2d(model, material, area, options, rep);
      if (!it) return it.error();
      rep.iterations = *it;
      break;
    }
    default:
      return make_error(where, std::string("scheme ") + rep.scheme +
                                   " does not apply to a flat 2D mesh (use naive, vangelder, "
                                   "wang-ch4, wang-ch5, wang-ch5-printed or wang-ch6)");
  }
  for (std::int32_t m = 0; m < model.node_count(); ++m) {
    const double mass = material.density * h * area[static_cast<size_t>(m)];
    model.node_mass[static_cast<size_t>(m)] = mass;
    model.node_damping[static_cast<size_t>(m)] = material.damping_ratio * mass;
  }
  if (scheme != Scheme::kWangCh6) {
    // residual: net rest preload force relative to the node's preload scale 64 D A_m / Ubar^3
    const auto f = rest_preload_imbalance(model);
    rep.node_residual.assign(static_cast<size_t>(model.node_count()), 0.0);
    rep.max_residual = 0.0;
    const auto stars = detail::node_stars(model);
    for (std::int32_t m = 0; m < model.node_count(); ++m) {
      const auto& star = stars[static_cast<size_t>(m)];
      double u2 = 0.0;
      for (const auto& s : star) u2 += s.u * s.u;
      if (star.empty() || area[static_cast<size_t>(m)] <= 0.0) continue;
      u2 /= static_cast<double>(star.size());
      const double scale = 64.0 * d * area[static_cast<size_t>(m)] / (u2 * std::sqrt(u2));
      const Vec3& v = f[static_cast<size_t>(m)];
      const double r = std::sqrt(v.x * v.x + v.y * v.y + v.z * v.z) / scale;
      rep.node_residual[static_cast<size_t>(m)] = r;
      rep.max_residual = std::max(rep.max_residual, r);
    }
  }
  if (std::abs(nu - 1.0 / 3.0) > 1e-9) {
    std::ostringstream os;
    os << "2D spring networks are locked to nu = 1/3; material '" << material.name
       << "' asks for nu = " << nu << " (axisymmetric stretch error (1-3nu)/2 = "
       << (1.0 - 3.0 * nu) / 2.0 << ", bending (1-3nu)/(3(1+nu)) = "
       << (1.0 - 3.0 * nu) / (3.0 * (1.0 + nu)) << ")";
    rep.warnings.push_back(os.str());
  }
  rep.rest_imbalance = detail::max_free_imbalance(model);
  bool preloaded = false;
  for (double p : model.spring_preload) preloaded |= p != 0.0;
  if (preloaded) {
    rep.transverse_negative_modes = transverse_negative_modes(model);
    if (rep.transverse_negative_modes > 0) {
      std::ostringstream os;
      os << rep.scheme << ": the flat preloaded sheet has " << rep.transverse_negative_modes
         << " unstable out-of-plane mode(s) (local buckling where compressed flexion springs "
            "outweigh the tensioned ones)";
      if (scheme == Scheme::kWangCh6)
        os << "; other preload weights (ParameterizationOptions::prestress_weight, "
              "isotropy_weight) or a smoother mesh usually remove them";
      rep.warnings.push_back(os.str());
    }
  }
  rep.solve_seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return rep;
}

}  // namespace trocar
