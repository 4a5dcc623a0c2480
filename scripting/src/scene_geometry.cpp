// A tissue's geometry: a mesh file or one of the builders (chain, grid, equilateral, cubic, bcc).
#include <filesystem>

#include "asset_paths.h"
#include "scene_readers.h"
#include "trocar/input_file.h"
#include "trocar/mesh_builders.h"
#include "trocar/mesh_io.h"

namespace trocar::lua::detail {

namespace {

// a builder sub-table: checks its keys, calls `fn(reader)` and returns its model result
template <typename Fn>
bool with_sub(const DeclReader& r, const char* key, const char* kind, std::vector<Problem>* problems,
              Fn&& fn) {
  const int t = r.push_table(key);
  if (!t) return false;
  DeclReader s(r.L(), t, r.what() + " " + key, kind, r.where(), problems);
  fn(s);
  lua_pop(r.L(), 1);
  return true;
}

}  // namespace

bool build_geometry(const DeclReader& r, const SceneContext& ctx, std::vector<Problem>* problems,
                    TissueModel* out, std::vector<float>* uv) {
  const std::string& what = r.what();
  int builders = 0;
  for (const char* k : {"mesh", "chain", "grid", "equilateral", "cubic", "bcc"}) builders += r.has(k);
  if (builders != 1) {
    r.problem(what + ": needs exactly one of mesh, chain, grid, equilateral, cubic, bcc (got " +
              std::to_string(builders) + ")");
    return false;
  }
  const std::size_t first_problem = problems->size();
  Result<TissueModel> m = make_error(what, "no geometry");
  bool have = false;

  if (r.has("mesh")) {
    namespace fs = std::filesystem;
    const std::string rel = r.string("mesh");
    // confined to the scenario's folder tree and the data folder (asset_paths.h)
    auto resolved = resolve_asset_path(rel, ctx.data_root, ctx.scenario_dir, ctx.data_root,
                                       kMaxMeshBytes, "mesh file");
    if (!resolved.ok()) {
      r.problem(what + ": " + resolved.error().message() + " (paths are relative to the data folder)");
      return false;
    }
    const fs::path full = resolved.value();
    const double scale = r.positive("scale", 1.0);
    if (!ctx.build_models) return false;
    if (full.extension() == ".msh") {
      auto vm = load_gmsh(full.string(), scale);
      if (!vm.ok()) {
        r.problem(what + ": " + vm.error().message());
        return false;
      }
      m = vm->tetrahedra.empty() ? build_triangle_mesh(vm->nodes, vm->triangles, rel)
                                 : build_tet_mesh(vm->nodes, vm->tetrahedra, rel);
    } else {
      auto sm = load_surface_mesh(full.string(), scale);
      if (!sm.ok()) {
        r.problem(what + ": " + sm.error().message());
        return false;
      }
      m = build_triangle_mesh(sm->nodes, sm->triangles, rel);  // keeps the node order
      if (uv) *uv = std::move(sm->uv);
    }
    have = true;
  }
  with_sub(r, "chain", "tissue.chain", problems, [&](const DeclReader& s) {
    ChainDef d;
    d.node_count = static_cast<std::int32_t>(s.integer("nodes", 2, 2, 1000000));
    d.length = s.positive("length", 1.0);
    d.flexion_springs = s.boolean("flexion", true);
    if (problems->size() == first_problem && ctx.build_models) { m = build_chain(d); have = true; }
  });
  with_sub(r, "grid", "tissue.grid", problems, [&](const DeclReader& s) {
    GridDef d;
    d.nx = static_cast<std::int32_t>(s.integer("nx", 2, 2, 100000));
    d.ny = static_cast<std::int32_t>(s.integer("ny", 2, 2, 100000));
    d.dx = s.positive("dx", 0.01);
    d.dy = s.positive("dy", 0.01);
    d.shear = s.boolean("shear", true);
    d.flexion = s.boolean("flexion", false);
    if (problems->size() == first_problem && ctx.build_models) { m = build_grid(d); have = true; }
  });
  with_sub(r, "equilateral", "tissue.equilateral", problems, [&](const DeclReader& s) {
    EquilateralDef d;
    d.cols = static_cast<std::int32_t>(s.integer("cols", 2, 2, 100000));
    d.rows = static_cast<std::int32_t>(s.integer("rows", 2, 2, 100000));
    d.spacing = s.positive("spacing", 0.01);
    d.flexion = s.boolean("flexion", false);
    if (problems->size() == first_problem && ctx.build_models) { m = build_equilateral(d); have = true; }
  });
  with_sub(r, "cubic", "tissue.cubic", problems, [&](const DeclReader& s) {
    CubicLatticeDef d;
    d.nx = static_cast<std::int32_t>(s.integer("nx", 2, 2, 10000));
    d.ny = static_cast<std::int32_t>(s.integer("ny", 2, 2, 10000));
    d.nz = static_cast<std::int32_t>(s.integer("nz", 2, 2, 10000));
    d.spacing = s.positive("spacing", 0.01);
    d.face_diagonals = s.boolean("face_diagonals", true);
    d.body_diagonals = s.boolean("body_diagonals", true);
    if (problems->size() == first_problem && ctx.build_models) { m = build_cubic_lattice(d); have = true; }
  });
  with_sub(r, "bcc", "tissue.bcc", problems, [&](const DeclReader& s) {
    BccLatticeDef d;
    d.nx = static_cast<std::int32_t>(s.integer("nx", 2, 2, 10000));
    d.ny = static_cast<std::int32_t>(s.integer("ny", 2, 2, 10000));
    d.nz = static_cast<std::int32_t>(s.integer("nz", 2, 2, 10000));
    d.spacing = s.positive("spacing", 0.01);
    if (problems->size() == first_problem && ctx.build_models) { m = build_bcc_lattice(d); have = true; }
  });
  if (!have) return false;
  if (!m.ok()) {
    r.problem(what + ": " + m.error().message());
    return false;
  }
  *out = std::move(m.value());
  return true;
}

}  // namespace trocar::lua::detail
