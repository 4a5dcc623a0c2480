// Structured mesh builders: chain, rectangular grid, equilateral triangles, cubic and BCC lattices.
// Geometry and topology only; k, P and masses stay zero for a parameterization to fill in.
#include "trocar/mesh_builders.h"

#include <cmath>
#include <limits>
#include <string>

#include "mesh_common.h"

namespace trocar {

using mesh_detail::check_counts;
using mesh_detail::check_spacing;
using mesh_detail::init_nodes;
using mesh_detail::push_spring;

Result<TissueModel> build_chain(const ChainDef& def) {
  const std::string where = "chain";
  std::vector<Vec3> nodes;
  if (!def.positions.empty()) {
    if (def.positions.size() < 2) return make_error(where, "positions: need at least 2 nodes");
    if (def.positions.size() > static_cast<std::size_t>(std::numeric_limits<std::int32_t>::max())) {
      return make_error(where, "positions: too many nodes");
    }
    for (std::size_t i = 0; i < def.positions.size(); ++i) {
      const double x = def.positions[i];
      if (!std::isfinite(x)) {
        return make_error(where, "positions[" + std::to_string(i) + "] is not a finite number");
      }
      if (i > 0 && !(x > def.positions[i - 1])) {
        return make_error(where, "positions[" + std::to_string(i) +
                                     "] is not greater than the previous position (the chain "
                                     "would have a zero-length or reversed spring)");
      }
      nodes.push_back({x, 0.0, 0.0});
    }
  } else {
    if (auto r = check_counts(where, def.node_count, {def.node_count}, 2); !r) return r.error();
    if (auto r = check_spacing(where, "length", def.length); !r) return r.error();
    const double step = def.length / (def.node_count - 1);
    for (std::int32_t i = 0; i < def.node_count; ++i) nodes.push_back({step * i, 0.0, 0.0});
  }
  TissueModel model;
  model.name = where;
  const auto n = static_cast<std::int32_t>(nodes.size());
  init_nodes(model, std::move(nodes));
  for (std::int32_t i = 0; i + 1 < n; ++i) push_spring(model, i, i + 1, SpringRole::kStructural);
  if (def.flexion_springs) {
    for (std::int32_t i = 0; i + 2 < n; ++i) push_spring(model, i, i + 2, SpringRole::kFlexion);
  }
  if (auto r = mesh_detail::check_spring_lengths(model, where); !r) return r.error();
  return model;
}

Result<TissueModel> build_grid(const GridDef& def) {
  const std::string where = "grid";
  const std::int64_t total = std::int64_t{def.nx} * def.ny;
  if (auto r = check_counts(where, total, {def.nx, def.ny}, 2); !r) return r.error();
  if (auto r = check_spacing(where, "dx", def.dx); !r) return r.error();
  if (auto r = check_spacing(where, "dy", def.dy); !r) return r.error();
  const std::int32_t nx = def.nx, ny = def.ny;
  auto id = [nx](std::int32_t i, std::int32_t j) { return j * nx + i; };

  std::vector<Vec3> nodes;
  nodes.reserve(static_cast<std::size_t>(total));
  for (std::int32_t j = 0; j < ny; ++j) {
    for (std::int32_t i = 0; i < nx; ++i) nodes.push_back({def.dx * i, def.dy * j, 0.0});
  }
  TissueModel model;
  model.name = where + " " + std::to_string(nx) + "x" + std::to_string(ny);
  init_nodes(model, std::move(nodes));
  mesh_detail::reserve_springs(model, total * 6);
  // Springs grouped by their lower node so the force pass walks memory in order.
  for (std::int32_t j = 0; j < ny; ++j) {
    for (std::int32_t i = 0; i < nx; ++i) {
      if (i + 1 < nx) push_spring(model, id(i, j), id(i + 1, j), SpringRole::kStructural);
      if (j + 1 < ny) push_spring(model, id(i, j), id(i, j + 1), SpringRole::kStructural);
      if (def.shear && i + 1 < nx && j + 1 < ny) {
        push_spring(model, id(i, j), id(i + 1, j + 1), SpringRole::kShear);
        push_spring(model, id(i + 1, j), id(i, j + 1), SpringRole::kShear);
      }
      if (def.flexion) {
        if (i + 2 < nx) push_spring(model, id(i, j), id(i + 2, j), SpringRole::kFlexion);
        if (j + 2 < ny) push_spring(model, id(i, j), id(i, j + 2), SpringRole::kFlexion);
      }
    }
  }
  // Two triangles per cell, counter-clockwise seen from +z.
  for (std::int32_t j = 0; j + 1 < ny; ++j) {
    for (std::int32_t i = 0; i + 1 < nx; ++i) {
      model.surface_triangles.push_back({{id(i, j), id(i + 1, j), id(i + 1, j + 1)}});
      model.surface_triangles.push_back({{id(i, j), id(i + 1, j + 1), id(i, j + 1)}});
    }
  }
  return model;
}

Result<TissueModel> build_equilateral(const EquilateralDef& def) {
  const std::string where = "equilateral";
  const std::int64_t total = std::int64_t{def.cols} * def.rows;
  if (auto r = check_counts(where, total, {def.cols, def.rows}, 2); !r) return r.error();
  if (auto r = check_spacing(where, "spacing", def.spacing); !r) return r.error();
  const std::int32_t cols = def.cols, rows = def.rows;
  const double s = def.spacing;
  const double row_height = s * std::sqrt(3.0) / 2.0;
  auto id = [cols](std::int32_t r, std::int32_t c) { return r * cols + c; };
  // Row r+1 neighbours of node (r, c): odd rows are shifted by +s/2, so the node up-right of
  // (r, c) has column c + (r odd), the one up-left column c - 1 + (r odd).
  auto up_right = [](std::int32_t r, std::int32_t c) { return c + (r % 2); };
  auto up_left = [](std::int32_t r, std::int32_t c) { return c - 1 + (r % 2); };
  auto in_row = [cols](std::int32_t c) { return c >= 0 && c < cols; };

  std::vector<Vec3> nodes;
  nodes.reserve(static_cast<std::size_t>(total));
  for (std::int32_t r = 0; r < rows; ++r) {
    const double shift = (r % 2) ? s / 2.0 : 0.0;
    for (std::int32_t c = 0; c < cols; ++c) nodes.push_back({s * c + shift, row_height * r, 0.0});
  }
  TissueModel model;
  model.name = where + " " + std::to_string(cols) + "x" + std::to_string(rows);
  init_nodes(model, std::move(nodes));
  mesh_detail::reserve_springs(model, total * 6);
  for (std::int32_t r = 0; r < rows; ++r) {
    for (std::int32_t c = 0; c < cols; ++c) {
      if (c + 1 < cols) push_spring(model, id(r, c), id(r, c + 1), SpringRole::kStructural);
      if (r + 1 < rows) {
        if (in_row(up_left(r, c))) {
          push_spring(model, id(r, c), id(r + 1, up_left(r, c)), SpringRole::kStructural);
        }
        if (in_row(up_right(r, c))) {
          push_spring(model, id(r, c), id(r + 1, up_right(r, c)), SpringRole::kStructural);
        }
      }
      if (def.flexion) {
        // Second neighbours along 0, 60 and 120 degrees: two rows up is exactly one column
        // right (60 degrees) or left (120 degrees), whatever the parity.
        if (c + 2 < cols) push_spring(model, id(r, c), id(r, c + 2), SpringRole::kFlexion);
        if (r + 2 < rows) {
          if (c + 1 < cols) push_spring(model, id(r, c), id(r + 2, c + 1), SpringRole::kFlexion);
          if (c - 1 >= 0) push_spring(model, id(r, c), id(r + 2, c - 1), SpringRole::kFlexion);
        }
      }
    }
  }
  // Triangles between rows r and r+1, counter-clockwise seen from +z: "up" triangles on an edge of
  // row r with their apex in row r+1, "down" triangles on an edge of row r+1 with their apex below.
  for (std::int32_t r = 0; r + 1 < rows; ++r) {
    for (std::int32_t c = 0; c + 1 < cols; ++c) {
      const std::int32_t apex = up_right(r, c);
      if (in_row(apex)) model.surface_triangles.push_back({{id(r, c), id(r, c + 1), id(r + 1, apex)}});
      const std::int32_t below = c + 1 - (r % 2);  // row-r node under the midpoint of row r+1's edge
      if (in_row(below)) {
        model.surface_triangles.push_back({{id(r, below), id(r + 1, c + 1), id(r + 1, c)}});
      }
    }
  }
  return model;
}

namespace {

/// Appends the quad (a, b, c, d), given in cyclic order, as two triangles whose normal points along
/// `outward`.
void push_quad(TissueModel& model, std::int32_t a, std::int32_t b, std::int32_t c, std::int32_t d,
               const Vec3& outward) {
  const auto& p = model.node_rest_pos;
  const Vec3 n = cross(p[static_cast<std::size_t>(b)] - p[static_cast<std::size_t>(a)],
                       p[static_cast<std::size_t>(c)] - p[static_cast<std::size_t>(a)]);
  if (dot(n, outward) < 0.0) std::swap(b, d);
  model.surface_triangles.push_back({{a, b, c}});
  model.surface_triangles.push_back({{a, c, d}});
}

/// Outward CCW triangles on the six faces of an (nx, ny, nz) box of nodes numbered by `id`.
template <typename Id>
void push_box_surface(TissueModel& model, std::int32_t nx, std::int32_t ny, std::int32_t nz,
                      Id id) {
  for (std::int32_t j = 0; j + 1 < ny; ++j) {
    for (std::int32_t i = 0; i + 1 < nx; ++i) {
      for (std::int32_t k : {0, nz - 1}) {
        push_quad(model, id(i, j, k), id(i + 1, j, k), id(i + 1, j + 1, k), id(i, j + 1, k),
                  {0.0, 0.0, k == 0 ? -1.0 : 1.0});
      }
    }
  }
  for (std::int32_t k = 0; k + 1 < nz; ++k) {
    for (std::int32_t i = 0; i + 1 < nx; ++i) {
      for (std::int32_t j : {0, ny - 1}) {
        push_quad(model, id(i, j, k), id(i + 1, j, k), id(i + 1, j, k + 1), id(i, j, k + 1),
                  {0.0, j == 0 ? -1.0 : 1.0, 0.0});
      }
    }
  }
  for (std::int32_t k = 0; k + 1 < nz; ++k) {
    for (std::int32_t j = 0; j + 1 < ny; ++j) {
      for (std::int32_t i : {0, nx - 1}) {
        push_quad(model, id(i, j, k), id(i, j + 1, k), id(i, j + 1, k + 1), id(i, j, k + 1),
                  {i == 0 ? -1.0 : 1.0, 0.0, 0.0});
      }
    }
  }
}

}  // namespace

Result<TissueModel> build_cubic_lattice(const CubicLatticeDef& def) {
  const std::string where = "cubic lattice";
  const std::int64_t total = std::int64_t{def.nx} * def.ny * def.nz;
  if (auto r = check_counts(where, total, {def.nx, def.ny, def.nz}, 2); !r) return r.error();
  if (auto r = check_spacing(where, "spacing", def.spacing); !r) return r.error();
  const std::int32_t nx = def.nx, ny = def.ny, nz = def.nz;
  const double h = def.spacing;
  auto id = [nx, ny](std::int32_t i, std::int32_t j, std::int32_t k) { return (k * ny + j) * nx + i; };

  std::vector<Vec3> nodes;
  nodes.reserve(static_cast<std::size_t>(total));
  for (std::int32_t k = 0; k < nz; ++k) {
    for (std::int32_t j = 0; j < ny; ++j) {
      for (std::int32_t i = 0; i < nx; ++i) nodes.push_back({h * i, h * j, h * k});
    }
  }
  TissueModel model;
  model.name = where + " " + std::to_string(nx) + "x" + std::to_string(ny) + "x" + std::to_string(nz);
  init_nodes(model, std::move(nodes));
  mesh_detail::reserve_springs(model, total * 13);
  for (std::int32_t k = 0; k < nz; ++k) {
    for (std::int32_t j = 0; j < ny; ++j) {
      for (std::int32_t i = 0; i < nx; ++i) {
        const bool px = i + 1 < nx, py = j + 1 < ny, pz = k + 1 < nz;
        const std::int32_t n0 = id(i, j, k);
        if (px) push_spring(model, n0, id(i + 1, j, k), SpringRole::kStructural);
        if (py) push_spring(model, n0, id(i, j + 1, k), SpringRole::kStructural);
        if (pz) push_spring(model, n0, id(i, j, k + 1), SpringRole::kStructural);
        if (def.face_diagonals) {
          if (px && py) {
            push_spring(model, n0, id(i + 1, j + 1, k), SpringRole::kShear);
            push_spring(model, id(i + 1, j, k), id(i, j + 1, k), SpringRole::kShear);
          }
          if (px && pz) {
            push_spring(model, n0, id(i + 1, j, k + 1), SpringRole::kShear);
            push_spring(model, id(i + 1, j, k), id(i, j, k + 1), SpringRole::kShear);
          }
          if (py && pz) {
            push_spring(model, n0, id(i, j + 1, k + 1), SpringRole::kShear);
            push_spring(model, id(i, j + 1, k), id(i, j, k + 1), SpringRole::kShear);
          }
        }
        if (def.body_diagonals && px && py && pz) {
          push_spring(model, n0, id(i + 1, j + 1, k + 1), SpringRole::kBodyDiagonal);
          push_spring(model, id(i + 1, j, k), id(i, j + 1, k + 1), SpringRole::kBodyDiagonal);
          push_spring(model, id(i, j + 1, k), id(i + 1, j, k + 1), SpringRole::kBodyDiagonal);
          push_spring(model, id(i + 1, j + 1, k), id(i, j, k + 1), SpringRole::kBodyDiagonal);
        }
      }
    }
  }
  push_box_surface(model, nx, ny, nz, id);
  return model;
}

Result<TissueModel> build_bcc_lattice(const BccLatticeDef& def) {
  const std::string where = "bcc lattice";
  const std::int64_t corners = std::int64_t{def.nx} * def.ny * def.nz;
  const std::int64_t cells = std::int64_t{def.nx - 1} * (def.ny - 1) * (def.nz - 1);
  if (auto r = check_counts(where, corners + (cells > 0 ? cells : 0), {def.nx, def.ny, def.nz}, 2);
      !r) {
    return r.error();
  }
  if (auto r = check_spacing(where, "spacing", def.spacing); !r) return r.error();
  const std::int32_t nx = def.nx, ny = def.ny, nz = def.nz;
  const double h = def.spacing;
  // Layer k holds the corner layer z = k h followed by the centre layer z = (k + 1/2) h, so every
  // spring joins nodes at most about two layers apart in index (good locality without reordering).
  const std::int32_t layer_corners = nx * ny;
  const std::int32_t layer = layer_corners + (nx - 1) * (ny - 1);
  auto id = [nx, layer](std::int32_t i, std::int32_t j, std::int32_t k) { return k * layer + j * nx + i; };
  auto centre = [nx, layer, layer_corners](std::int32_t i, std::int32_t j, std::int32_t k) {
    return k * layer + layer_corners + j * (nx - 1) + i;
  };
  auto is_centre = [layer, layer_corners](std::int32_t n) { return n % layer >= layer_corners; };

  std::vector<Vec3> nodes;
  nodes.reserve(static_cast<std::size_t>(corners + cells));
  for (std::int32_t k = 0; k < nz; ++k) {
    for (std::int32_t j = 0; j < ny; ++j) {
      for (std::int32_t i = 0; i < nx; ++i) nodes.push_back({h * i, h * j, h * k});
    }
    if (k + 1 == nz) break;
    for (std::int32_t j = 0; j + 1 < ny; ++j) {
      for (std::int32_t i = 0; i + 1 < nx; ++i) {
        nodes.push_back({h * (i + 0.5), h * (j + 0.5), h * (k + 0.5)});
      }
    }
  }
  TissueModel model;
  model.name = where + " " + std::to_string(nx) + "x" + std::to_string(ny) + "x" + std::to_string(nz);
  init_nodes(model, std::move(nodes));
  model.tetrahedra.reserve(static_cast<std::size_t>(cells) * 12);

  auto push_tet = [&model](std::int32_t a, std::int32_t b, std::int32_t c, std::int32_t d) {
    const auto& p = model.node_rest_pos;
    auto at = [&p](std::int32_t n) { return p[static_cast<std::size_t>(n)]; };
    if (tet_signed_volume(at(a), at(b), at(c), at(d)) < 0.0) std::swap(c, d);
    model.tetrahedra.push_back({{a, b, c, d}});
  };
  // Cell faces, as the four corner offsets in cyclic order, for the -x/+x, -y/+y, -z/+z faces.
  struct Face {
    int axis, side;
    int corner[4][3];
  };
  static constexpr Face kFaces[6] = {
      {0, 0, {{0, 0, 0}, {0, 1, 0}, {0, 1, 1}, {0, 0, 1}}},
      {0, 1, {{1, 0, 0}, {1, 1, 0}, {1, 1, 1}, {1, 0, 1}}},
      {1, 0, {{0, 0, 0}, {1, 0, 0}, {1, 0, 1}, {0, 0, 1}}},
      {1, 1, {{0, 1, 0}, {1, 1, 0}, {1, 1, 1}, {0, 1, 1}}},
      {2, 0, {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}}},
      {2, 1, {{0, 0, 1}, {1, 0, 1}, {1, 1, 1}, {0, 1, 1}}},
  };
  const std::int32_t ncell[3] = {nx - 1, ny - 1, nz - 1};
  for (std::int32_t k = 0; k + 1 < nz; ++k) {
    for (std::int32_t j = 0; j + 1 < ny; ++j) {
      for (std::int32_t i = 0; i + 1 < nx; ++i) {
        const std::int32_t cell[3] = {i, j, k};
        const std::int32_t c0 = centre(i, j, k);
        for (const Face& f : kFaces) {
          std::int32_t q[4];
          for (int m = 0; m < 4; ++m) {
            q[m] = id(i + f.corner[m][0], j + f.corner[m][1], k + f.corner[m][2]);
          }
          const bool boundary = f.side == 0 ? cell[f.axis] == 0 : cell[f.axis] + 1 == ncell[f.axis];
          if (boundary) {
            // Half octahedron (pyramid from the centre) split along the diagonal q0-q2.
            push_tet(c0, q[0], q[1], q[2]);
            push_tet(c0, q[0], q[2], q[3]);
          } else if (f.side == 1) {
            // Interior face, visited once from its lower cell: octahedron around c0-c1.
            std::int32_t nb[3] = {i, j, k};
            nb[f.axis] += 1;
            const std::int32_t c1 = centre(nb[0], nb[1], nb[2]);
            for (int m = 0; m < 4; ++m) push_tet(c0, c1, q[m], q[(m + 1) % 4]);
          }
        }
      }
    }
  }
  if (auto r = mesh_detail::add_tet_topology(model, where); !r) return r.error();
  // Roles from the node kinds at the ends (add_tet_topology made every edge kStructural).
  for (std::size_t s = 0; s < model.spring_nodes.size(); ++s) {
    const auto [a, b] = model.spring_nodes[s];
    const bool ca = is_centre(a), cb = is_centre(b);
    if (ca != cb) {
      model.spring_role[s] = SpringRole::kBodyDiagonal;
    } else if (!ca && std::abs(model.spring_rest_length[s] - h) > 1e-9 * h) {
      model.spring_role[s] = SpringRole::kShear;  // boundary face diagonal
    }
  }
  return model;
}

}  // namespace trocar
