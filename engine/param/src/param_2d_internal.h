// Internal pieces of the 2D parameterization shared by param_2d.cpp and param_2d_ch6.cpp.
#pragma once

#include <array>
#include <cmath>
#include <vector>

#include "trocar/material.h"
#include "trocar/parameterize.h"
#include "trocar/result.h"
#include "trocar/tissue_model.h"

namespace trocar::detail {

/// One spring seen from one of its end nodes: rest length U (m) and the angle beta of the
/// direction to the other end from the x axis (rad).
struct StarSpring {
  std::int32_t spring = 0;
  double u = 0.0;
  double beta = 0.0;
};

/// Incident springs of every node.
inline std::vector<std::vector<StarSpring>> node_stars(const TissueModel& model) {
  std::vector<std::vector<StarSpring>> stars(static_cast<size_t>(model.node_count()));
  for (std::int32_t s = 0; s < model.spring_count(); ++s) {
    const auto& e = model.spring_nodes[static_cast<size_t>(s)];
    const Vec3& a = model.node_rest_pos[static_cast<size_t>(e.a)];
    const Vec3& b = model.node_rest_pos[static_cast<size_t>(e.b)];
    const double u = model.spring_rest_length[static_cast<size_t>(s)];
    const double beta = std::atan2(b.y - a.y, b.x - a.x);
    stars[static_cast<size_t>(e.a)].push_back({s, u, beta});
    stars[static_cast<size_t>(e.b)].push_back({s, u, beta + 3.141592653589793});
  }
  return stars;
}

inline std::vector<StarSpring> node_star(const TissueModel& model, std::int32_t node) {
  std::vector<StarSpring> star;
  for (std::int32_t s = 0; s < model.spring_count(); ++s) {
    const auto& e = model.spring_nodes[static_cast<size_t>(s)];
    if (e.a != node && e.b != node) continue;
    const std::int32_t other = e.a == node ? e.b : e.a;
    const Vec3& a = model.node_rest_pos[static_cast<size_t>(node)];
    const Vec3& b = model.node_rest_pos[static_cast<size_t>(other)];
    star.push_back({s, model.spring_rest_length[static_cast<size_t>(s)],
                    std::atan2(b.y - a.y, b.x - a.x)});
  }
  return star;
}

/// Row coefficients of the ten Ch. 6 preload conditions for one spring of a star (see
/// preload_conditions_2d in param_1d2d.h for order and scales), before scaling.
inline std::array<double, 10> preload_row_coefficients(const StarSpring& s) {
  const double u = s.u, u3 = u * u * u;
  const double s2 = std::sin(2 * s.beta), c2 = std::cos(2 * s.beta);
  const double s4 = std::sin(4 * s.beta), c4 = std::cos(4 * s.beta);
  return {u, u * s2, u * c2, u3 * s2, u3 * c2, u3 * s4, u3 * c4, u3, std::sin(s.beta),
          std::cos(s.beta)};
}

/// Scales of the ten rows (targets: all 0 except row 7, whose target is -64 D A_m).
inline std::array<double, 10> preload_row_scales(const std::vector<StarSpring>& star, double d,
                                                 double area) {
  double u2 = 0.0;
  for (const auto& s : star) u2 += s.u * s.u;
  u2 = star.empty() ? 1.0 : u2 / static_cast<double>(star.size());
  const double s3 = 64.0 * d * area;
  const double s1 = s3 / u2, sf = s3 / (u2 * std::sqrt(u2));
  return {s1, s1, s1, s3, s3, s3, s3, s3, sf, sf};
}

inline std::array<double, 10> preload_rows(const std::vector<StarSpring>& star,
                                           const std::vector<double>& preload, double d,
                                           double area) {
  std::array<double, 10> r{};
  for (const auto& s : star) {
    const auto c = preload_row_coefficients(s);
    for (int j = 0; j < 10; ++j) r[j] += c[j] * preload[static_cast<size_t>(s.spring)];
  }
  r[7] += 64.0 * d * area;
  const auto sc = preload_row_scales(star, d, area);
  for (int j = 0; j < 10; ++j) r[j] /= sc[j];
  return r;
}

/// Ch. 6 solve on a triangle mesh with flexion springs (param_2d_ch6.cpp). Fills P and k, the
/// report's node residuals and timing notes; returns the summed active-set iterations.
Result<int> solve_ch6_2d(TissueModel& model, const Material& material,
                         const std::vector<double>& area, const ParameterizationOptions& options,
                         ParameterizationReport& report);

}  // namespace trocar::detail
