// Scene declarations: scenario{}, materials, tissue, region, attachment, port, instrument, camera,
// effects -> trocar::WorldDef. Every problem is collected; nothing is simulated.
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <limits>

#include "scenario_internal.h"
#include "trocar/lua/effects.h"
#include "trocar/mesh_builders.h"
#include "trocar/parameterize.h"
#include "trocar/mesh_io.h"

namespace trocar::lua::detail {

namespace {

std::string quoted(const std::string& kind, const std::string& name) { return kind + " '" + name + "'"; }

std::string with_suggestion(const std::string& msg, const std::string& word,
                            const std::vector<std::string>& candidates) {
  const std::string s = suggest(word, candidates);
  return s.empty() ? msg : msg + "; did you mean '" + s + "'?";
}

template <typename Map>
std::vector<std::string> keys_of(const Map& m) {
  std::vector<std::string> out;
  for (const auto& [k, v] : m) out.push_back(k);
  return out;
}

// material keys over a base material
Material read_material(const DeclReader& r, Material m) {
  m.young_modulus = r.number_in("E", m.young_modulus, 0.0, true, 1e300, false);
  m.poisson_ratio = r.number_in("nu", m.poisson_ratio, -1.0, true, 0.5, true);
  m.density = r.number_in("density", m.density, 0.0, true, 1e300, false);
  m.thickness = r.non_negative("thickness", m.thickness);
  m.damping_ratio = r.non_negative("damping", m.damping_ratio);
  m.tear_strain = r.non_negative("tear_strain", m.tear_strain);
  return m;
}

std::vector<std::string> scheme_names() {
  std::vector<std::string> out;
  for (Scheme s : {Scheme::kNaive, Scheme::kVanGelder, Scheme::kWangCh4, Scheme::kWangCh5,
                   Scheme::kWangCh5Printed, Scheme::kWangCh6, Scheme::kWangCh7,
                   Scheme::kWangCh7Printed, Scheme::kBccUniform})
    out.emplace_back(scheme_name(s));
  return out;
}

std::vector<std::string> integrator_names() {
  return {"forward-euler-wang", "symplectic-euler", "velocity-verlet", "implicit-euler"};
}

bool in_box(const Vec3& p, const Vec3& lo, const Vec3& hi) {
  return p.x >= lo.x && p.x <= hi.x && p.y >= lo.y && p.y <= hi.y && p.z >= lo.z && p.z <= hi.z;
}

// nodes of `model` (at rest) that a region selects
std::vector<std::int32_t> nodes_in(const RegionDef& r, const TissueModel& model) {
  if (r.shape == RegionShape::kNodes) return r.nodes;
  std::vector<std::int32_t> out;
  for (std::int32_t i = 0; i < model.node_count(); ++i) {
    const Vec3& p = model.node_rest_pos[i];
    if (r.shape == RegionShape::kBox ? in_box(p, r.box_min, r.box_max)
                                     : norm(p - r.center) <= r.radius)
      out.push_back(i);
  }
  return out;
}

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

/// Builds the geometry of one tissue. Returns false (with problems) if it cannot.
bool build_geometry(const DeclReader& r, const SceneContext& ctx, std::vector<Problem>* problems,
                    TissueModel* out) {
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
    const fs::path full = fs::path(ctx.data_root) / rel;
    std::error_code ec;
    if (rel.empty() || !fs::is_regular_file(full, ec)) {
      r.problem(what + ": mesh file '" + rel + "' not found (paths are relative to the data folder)");
      return false;
    }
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
      m = build_triangle_mesh(sm->nodes, sm->triangles, rel);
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

}  // namespace

void load_material_library(SceneContext& ctx, std::vector<Problem>* problems,
                           const SandboxLimits& limits) {
  const std::string display = "assets/materials.lua";
  const std::string path = ctx.data_root + "/" + display;
  Sandbox sb(limits, "");
  lua_State* L = sb.state();
  bind_named_declaration(L, "material");
  Result<void> r = sb.run_file(path, 0, display);
  if (!r.ok()) {
    problems->push_back(problem_from_lua_message(r.error().message(), display));
    return;
  }
  sb.set_unlimited_memory(true);
  for (const Decl& d : recorded_declarations(L)) {
    lua_rawgeti(L, LUA_REGISTRYINDEX, d.body);
    DeclReader rd(L, -1, quoted("material", d.name), "material", d.where, problems);
    Material base;
    if (rd.has("base")) {
      const std::string b = rd.string("base");
      auto it = ctx.library.find(b);
      if (it == ctx.library.end())
        rd.problem(with_suggestion(rd.what() + ": unknown base material '" + b + "'", b,
                                   keys_of(ctx.library)));
      else
        base = it->second;
    } else {
      for (const char* req : {"E", "nu", "density"})
        if (!rd.has(req)) rd.problem(rd.what() + ": library materials need '" + req + "'");
    }
    Material m = read_material(rd, base);
    m.name = d.name;
    if (ctx.library.count(d.name)) rd.problem(rd.what() + " is declared twice");
    ctx.library[d.name] = m;
    ctx.library_where[d.name] = d.where;
    lua_pop(L, 1);
  }
}

void read_scene(lua_State* L, const std::vector<Decl>& decls, SceneContext& ctx, Scenario& s,
                std::vector<Problem>* problems) {
  WorldDef& w = s.world;
  auto problem_at = [&](const SourceLine& where, const std::string& msg) {
    problems->push_back(Problem{where.file, where.line, msg});
  };

  // scenario {}: exactly one
  int headers = 0;
  for (const Decl& d : decls) {
    if (d.kind != "scenario") continue;
    if (++headers > 1) {
      problem_at(d.where, "scenario {} is declared more than once");
      continue;
    }
    lua_rawgeti(L, LUA_REGISTRYINDEX, d.body);
    DeclReader r(L, -1, "scenario", "scenario", d.where, problems);
    s.info.name = r.string("name");
    s.info.title = r.string("title", s.info.name);
    s.info.version = r.string("version", "1");
    s.info.description = r.string("description");
    s.info.dt = r.number_in("dt", 1e-3, 0.0, true, 0.1, false);
    s.info.duration = r.positive("duration", 600.0);
    w.gravity = r.vec3("gravity", w.gravity);
    w.max_tool_travel = r.positive("max_tool_travel", w.max_tool_travel);
    s.procedure.check_interval = r.non_negative("check_interval", 0.0);
    lua_pop(L, 1);
  }
  if (headers == 0)
    problems->push_back(Problem{s.display_path, 0, "missing scenario { name = \"...\" } declaration"});

  // regions first (tissues' fixed lists refer to them), geometry only
  std::map<std::string, RegionDef> regions;
  std::map<std::string, SourceLine> region_where;
  for (const Decl& d : decls) {
    if (d.kind != "region") continue;
    lua_rawgeti(L, LUA_REGISTRYINDEX, d.body);
    DeclReader r(L, -1, quoted("region", d.name), "region", d.where, problems);
    RegionDef rd;
    rd.name = d.name;
    rd.tissue = r.string("tissue");
    const int shapes = r.has("box") + r.has("sphere") + r.has("nodes");
    if (shapes != 1) r.problem(r.what() + ": needs exactly one of box, sphere, nodes");
    if (int t = r.push_table("box")) {
      DeclReader b(L, t, r.what() + " box", "box", d.where, problems);
      rd.shape = RegionShape::kBox;
      rd.box_min = b.vec3("min", {});
      rd.box_max = b.vec3("max", {});
      if (rd.box_min.x > rd.box_max.x || rd.box_min.y > rd.box_max.y || rd.box_min.z > rd.box_max.z)
        r.problem(r.what() + ": box min must be <= max on every axis");
      lua_pop(L, 1);
    }
    if (int t = r.push_table("sphere")) {
      DeclReader b(L, t, r.what() + " sphere", "sphere", d.where, problems);
      rd.shape = RegionShape::kSphere;
      rd.center = b.vec3("center", {});
      rd.radius = b.positive("radius", 0.01);
      lua_pop(L, 1);
    }
    if (int t = r.push_table("nodes")) {
      rd.shape = RegionShape::kNodes;
      if (rd.tissue.empty()) r.problem(r.what() + ": a node list needs 'tissue'");
      const int n = array_length(L, t);
      for (int i = 1; i <= n; ++i) {
        lua_rawgeti(L, t, i);
        if (!lua_isinteger(L, -1) || lua_tointeger(L, -1) < 1)
          r.problem(r.what() + ": nodes[" + std::to_string(i) + "] must be a node number >= 1");
        else
          rd.nodes.push_back(static_cast<std::int32_t>(lua_tointeger(L, -1) - 1));
        lua_pop(L, 1);
      }
      if (n == 0) r.problem(r.what() + ": the node list is empty");
      lua_pop(L, 1);
    }
    rd.tip_tolerance = r.positive("tip_tolerance", rd.tip_tolerance);
    rd.cover_radius = r.positive("cover_radius", rd.cover_radius);
    if (regions.count(d.name)) r.problem(r.what() + " is declared twice");
    regions[d.name] = rd;
    region_where[d.name] = d.where;
    lua_pop(L, 1);
  }

  // tissues
  std::map<std::string, int> fixed_decl;  // tissue -> decl index, for the fixed pass
  for (std::size_t di = 0; di < decls.size(); ++di) {
    const Decl& d = decls[di];
    if (d.kind != "tissue") continue;
    lua_rawgeti(L, LUA_REGISTRYINDEX, d.body);
    DeclReader r(L, -1, quoted("tissue", d.name), "tissue", d.where, problems);
    if (ctx.tissue_index.count(d.name)) r.problem(r.what() + " is declared twice");

    // material
    Material mat;
    bool mat_ok = false;
    if (r.type("material") == LUA_TSTRING) {
      const std::string name = r.string("material");
      auto it = ctx.library.find(name);
      if (it == ctx.library.end()) {
        r.problem(with_suggestion(r.what() + ": unknown material '" + name + "' (not in assets/materials.lua)",
                                  name, keys_of(ctx.library)));
      } else {
        mat = it->second;
        mat_ok = true;
      }
    } else if (int t = r.push_table("material")) {
      DeclReader mr(L, t, r.what() + " material", "material", d.where, problems);
      Material base;
      bool base_ok = true;
      if (mr.has("base")) {
        const std::string b = mr.string("base");
        auto it = ctx.library.find(b);
        base_ok = it != ctx.library.end();
        if (!base_ok)
          mr.problem(with_suggestion(mr.what() + ": unknown base material '" + b + "'", b,
                                     keys_of(ctx.library)));
        else
          base = it->second;
      } else {
        for (const char* req : {"E", "nu", "density"})
          if (!mr.has(req)) mr.problem(mr.what() + ": needs '" + req + "' (or a 'base')");
      }
      const std::size_t before = problems->size();
      mat = read_material(mr, base);
      mat.name = d.name;
      mat_ok = base_ok && problems->size() == before;
      lua_pop(L, 1);
    }
    s.materials[d.name] = mat;

    // model and integrator names
    const std::string model_name = r.string("model", "naive");
    Scheme scheme = Scheme::kNaive;
    bool scheme_ok = false;
    if (model_name == "fem-linear" || model_name == "fem-corotational") {
      r.problem(r.what() + ": model '" + model_name + "' is not available in scenes yet (the world "
                "steps spring models only); use a spring scheme");
    } else if (!parse_scheme(model_name, &scheme)) {
      std::vector<std::string> names = scheme_names();
      names.emplace_back("fem-linear");
      names.emplace_back("fem-corotational");
      r.problem(with_suggestion(r.what() + ": unknown model '" + model_name + "'", model_name, names));
    } else {
      scheme_ok = true;
    }
    TissueDef td;
    td.name = d.name;
    const std::string integ = r.string("integrator", "symplectic-euler");
    if (!parse_integrator(integ.c_str(), &td.settings.integrator))
      r.problem(with_suggestion(r.what() + ": unknown integrator '" + integ + "'", integ,
                                integrator_names()));
    td.settings.substeps = static_cast<int>(r.integer("substeps", 1, 1, 1000));
    td.gravity_scale = r.number("gravity_scale", 1.0);
    // NaN fallback: absent, or not three numbers (vec3() has reported that already)
    if (const Vec3 c = r.vec3("color", Vec3{NAN, NAN, NAN}); std::isfinite(c.x)) {
      if (c.x >= 0.0 && c.x <= 1.0 && c.y >= 0.0 && c.y <= 1.0 && c.z >= 0.0 && c.z <= 1.0) {
        for (int k = 0; k < 3; ++k) td.display_color[k] = static_cast<float>(c[k]);
      } else {
        r.problem(r.what() + ": color components must be in [0, 1]");
      }
    }
    td.collide = r.boolean("collide", true);
    td.contact_stiffness = r.positive("contact_stiffness", td.contact_stiffness);
    td.contact_damping = r.non_negative("contact_damping", td.contact_damping);
    td.contact_margin = r.non_negative("contact_margin", td.contact_margin);
    td.tear_strain = r.non_negative("tear_strain", mat.tear_strain);
    td.tear_duration = r.non_negative("tear_duration", td.tear_duration);
    const double stiffness_scale = r.positive("stiffness", 1.0);
    const Vec3 origin = r.vec3("origin", {});
    if (r.has("fixed")) fixed_decl[d.name] = static_cast<int>(di);

    // geometry and parameters
    TissueModel model;
    if (build_geometry(r, ctx, problems, &model) && mat_ok && scheme_ok) {
      for (Vec3& p : model.node_rest_pos) p += origin;
      model.name = d.name;
      auto rep = parameterize(model, mat, scheme);
      if (!rep.ok()) {
        r.problem(r.what() + ": " + rep.error().message());
      } else {
        if (ctx.warnings)
          for (const std::string& note : rep->warnings)
            ctx.warnings->push_back({r.where().file, r.where().line, r.what() + ": " + note});
        for (double& k : model.spring_stiffness) k *= stiffness_scale;
        td.model = std::move(model);
      }
    }
    ctx.tissue_index[d.name] = static_cast<int>(w.tissues.size());
    w.tissues.push_back(std::move(td));
    lua_pop(L, 1);
  }
  const std::vector<std::string> tissue_names = keys_of(ctx.tissue_index);
  auto tissue_model = [&](const std::string& name) -> TissueModel* {
    auto it = ctx.tissue_index.find(name);
    if (it == ctx.tissue_index.end()) return nullptr;
    TissueModel& m = w.tissues[static_cast<std::size_t>(it->second)].model;
    return m.node_count() > 0 ? &m : nullptr;
  };

  // regions into the world, with their rest node sets
  for (auto& [name, rd] : regions) {
    const SourceLine& where = region_where[name];
    if (!rd.tissue.empty() && !ctx.tissue_index.count(rd.tissue)) {
      problem_at(where, with_suggestion("region '" + name + "': unknown tissue '" + rd.tissue + "'",
                                        rd.tissue, tissue_names));
      continue;
    }
    if (TissueModel* m = rd.tissue.empty() ? nullptr : tissue_model(rd.tissue)) {
      for (std::int32_t n : rd.nodes)
        if (n >= m->node_count())
          problem_at(where, "region '" + name + "': node " + std::to_string(n + 1) +
                                " is out of range (tissue '" + rd.tissue + "' has " +
                                std::to_string(m->node_count()) + " nodes)");
      ctx.region_nodes[name] = nodes_in(rd, *m);
      if (ctx.region_nodes[name].empty())
        problem_at(where, "region '" + name + "' selects no nodes of tissue '" + rd.tissue + "'");
    }
    w.regions.push_back(rd);
  }
  const std::vector<std::string> region_names = keys_of(regions);

  // fixed nodes
  for (const auto& [tname, di] : fixed_decl) {
    const Decl& d = decls[static_cast<std::size_t>(di)];
    lua_rawgeti(L, LUA_REGISTRYINDEX, d.body);
    // kind "": the tissue pass already checked the keys
    DeclReader r(L, -1, quoted("tissue", d.name), "", d.where, problems);
    std::vector<RegionDef> sel;
    auto add_region = [&](const std::string& rn) {
      auto it = regions.find(rn);
      if (it == regions.end()) {
        r.problem(with_suggestion(r.what() + ": fixed: unknown region '" + rn + "'", rn, region_names));
      } else if (!it->second.tissue.empty() && it->second.tissue != tname) {
        r.problem(r.what() + ": fixed: region '" + rn + "' belongs to tissue '" + it->second.tissue + "'");
      } else {
        sel.push_back(it->second);
      }
    };
    lua_pushstring(L, "fixed");
    lua_rawget(L, -2);
    const int f = lua_gettop(L);
    if (lua_type(L, f) == LUA_TSTRING) {
      add_region(lua_tostring(L, f));
    } else if (lua_type(L, f) == LUA_TTABLE && array_length(L, f) > 0) {
      for (int i = 1; i <= array_length(L, f); ++i) {
        lua_rawgeti(L, f, i);
        if (lua_type(L, -1) == LUA_TSTRING) add_region(lua_tostring(L, -1));
        else r.problem(r.what() + ": fixed: list items must be region names");
        lua_pop(L, 1);
      }
    } else if (lua_type(L, f) == LUA_TTABLE) {
      DeclReader b(L, f, r.what() + " fixed box", "box", d.where, problems);
      RegionDef rd;
      rd.shape = RegionShape::kBox;
      rd.box_min = b.vec3("min", {});
      rd.box_max = b.vec3("max", {});
      sel.push_back(rd);
    } else {
      r.problem(r.what() + ": fixed must be a region name, a list of names or a box {min=, max=}");
    }
    lua_pop(L, 2);
    if (TissueModel* m = tissue_model(tname)) {
      int count = 0;
      for (const RegionDef& rd : sel)
        for (std::int32_t n : nodes_in(rd, *m))
          if (n >= 0 && n < m->node_count()) {
            m->node_kind[static_cast<std::size_t>(n)] = NodeKind::kPinned;
            ++count;
          }
      if (count == 0 && !sel.empty())
        problem_at(d.where, "tissue '" + tname + "': fixed selects no nodes");
    }
  }
  // attachments between tissues
  for (const Decl& d : decls) {
    if (d.kind != "attachment") continue;
    lua_rawgeti(L, LUA_REGISTRYINDEX, d.body);
    DeclReader r(L, -1, quoted("attachment", d.name), "attachment", d.where, problems);
    TissueAttachmentDef ad;
    ad.name = d.name;
    ad.tissue_a = r.string("a");
    ad.tissue_b = r.string("b");
    const std::string region = r.string("region");
    const double max_distance = r.positive("max_distance", 0.005);
    ad.stiffness = r.positive("stiffness", ad.stiffness);
    ad.damping = r.non_negative("damping", ad.damping);
    lua_pop(L, 1);
    bool ok = true;
    for (const std::string& t : {ad.tissue_a, ad.tissue_b})
      if (!t.empty() && !ctx.tissue_index.count(t)) {
        r.problem(with_suggestion(r.what() + ": unknown tissue '" + t + "'", t, tissue_names));
        ok = false;
      }
    if (ad.tissue_a == ad.tissue_b) {
      r.problem(r.what() + ": a and b must be different tissues");
      ok = false;
    }
    auto rit = regions.find(region);
    if (!region.empty() && rit == regions.end()) {
      r.problem(with_suggestion(r.what() + ": unknown region '" + region + "'", region, region_names));
      ok = false;
    }
    TissueModel* ma = tissue_model(ad.tissue_a);
    TissueModel* mb = tissue_model(ad.tissue_b);
    if (ok && ma && mb && rit != regions.end()) {
      for (std::int32_t na : nodes_in(rit->second, *ma)) {
        if (na < 0 || na >= ma->node_count()) continue;
        const Vec3 p = ma->node_rest_pos[static_cast<std::size_t>(na)];
        std::int32_t best = -1;
        double best_d = max_distance;
        for (std::int32_t nb = 0; nb < mb->node_count(); ++nb) {
          const double dist = norm(mb->node_rest_pos[static_cast<std::size_t>(nb)] - p);
          if (dist <= best_d) {
            best_d = dist;
            best = nb;
          }
        }
        if (best >= 0) ad.node_pairs.push_back({na, best});
      }
      if (ad.node_pairs.empty())
        r.problem(r.what() + ": no node of '" + ad.tissue_b + "' lies within max_distance = " +
                  fmt(max_distance) + " m of region '" + region + "'");
    }
    w.attachments.push_back(std::move(ad));
  }

  // ports and instruments
  for (const Decl& d : decls) {
    if (d.kind != "port") continue;
    lua_rawgeti(L, LUA_REGISTRYINDEX, d.body);
    DeclReader r(L, -1, quoted("port", d.name), "port", d.where, problems);
    if (ctx.ports.count(d.name)) r.problem(r.what() + " is declared twice");
    ctx.ports[d.name] = r.vec3("position", {});
    s.ports.push_back(d.name);
    lua_pop(L, 1);
  }
  const std::vector<std::string> port_names = keys_of(ctx.ports);
  for (const Decl& d : decls) {
    if (d.kind != "instrument") continue;
    lua_rawgeti(L, LUA_REGISTRYINDEX, d.body);
    DeclReader r(L, -1, quoted("instrument", d.name), "instrument", d.where, problems);
    InstrumentDef id;
    id.name = d.name;
    const std::string kind = r.string("kind", "grasper");
    if (kind == "grasper") id.kind = InstrumentKind::kGrasper;
    else if (kind == "stapler") id.kind = InstrumentKind::kStapler;
    else if (kind == "cautery") id.kind = InstrumentKind::kCautery;
    else r.problem(with_suggestion(r.what() + ": unknown kind '" + kind + "'", kind,
                                   {"grasper", "stapler", "cautery"}));
    const std::string port = r.string("port");
    auto pit = ctx.ports.find(port);
    if (!port.empty() && pit == ctx.ports.end())
      r.problem(with_suggestion(r.what() + ": unknown port '" + port + "'", port, port_names));
    else if (pit != ctx.ports.end())
      id.port = pit->second;
    id.initial_tip = r.vec3("tip", {});
    id.shaft_length = r.positive("shaft_length", id.shaft_length);
    id.shaft_radius = r.positive("shaft_radius", id.shaft_radius);
    id.jaw_length = r.positive("jaw_length", id.jaw_length);
    id.jaw_radius = r.positive("jaw_radius", id.jaw_radius);
    id.jaw_opening = r.number_in("jaw_opening", id.jaw_opening, 0.0, true, 3.14159, false);
    id.motion_scale = r.positive("motion_scale", id.motion_scale);
    id.grasp_stiffness = r.positive("grasp_stiffness", id.grasp_stiffness);
    id.grasp_damping = r.non_negative("grasp_damping", id.grasp_damping);
    id.grasp_margin = r.non_negative("grasp_margin", id.grasp_margin);
    id.force_threshold = r.non_negative("force_threshold", id.force_threshold);
    for (const InstrumentDef& other : w.instruments)
      if (other.name == id.name) r.problem(r.what() + " is declared twice");
    w.instruments.push_back(id);
    lua_pop(L, 1);
  }

  // camera
  int cameras = 0;
  for (const Decl& d : decls) {
    if (d.kind != "camera") continue;
    lua_rawgeti(L, LUA_REGISTRYINDEX, d.body);
    DeclReader r(L, -1, "camera", "camera", d.where, problems);
    if (++cameras > 1) r.problem("camera {} is declared more than once");
    w.camera.present = true;
    w.camera.port = r.vec3("position", {});
    w.camera.direction = r.vec3("direction", w.camera.direction);
    w.camera.up = r.vec3("up", w.camera.up);
    w.camera.scope_angle = r.number_in("scope_angle", w.camera.scope_angle, -1.6, false, 1.6, false);
    w.camera.fov = r.number_in("fov", w.camera.fov, 0.0, true, 3.0, false);
    if (norm(w.camera.direction) == 0.0) r.problem("camera: direction must not be zero");
    lua_pop(L, 1);
  }

  // effects { "bleeding", smoke = { density = 0.5 } }
  const std::vector<std::string> known_effects = effect_names();
  for (const Decl& d : decls) {
    if (d.kind != "effects") continue;
    lua_rawgeti(L, LUA_REGISTRYINDEX, d.body);
    const int t = lua_gettop(L);
    auto declare = [&](const std::string& name, int settings_index) {
      const EffectInfo* info = find_effect(name);
      if (!info) {
        problem_at(d.where, with_suggestion("unknown effect '" + name + "'", name, known_effects));
        return;
      }
      for (const EffectDecl& e : s.effects)
        if (e.name == name) {
          problem_at(d.where, "effect '" + name + "' is declared twice");
          return;
        }
      EffectDecl e;
      e.name = name;
      if (settings_index) {
        lua_pushnil(L);
        while (lua_next(L, settings_index) != 0) {
          const bool key_ok = lua_type(L, -2) == LUA_TSTRING;
          const std::string key = key_ok ? lua_tostring(L, -2) : "?";
          if (!key_ok || lua_type(L, -1) != LUA_TNUMBER) {
            problem_at(d.where, "effect '" + name + "': settings must be name = number");
          } else if (std::find(info->settings.begin(), info->settings.end(), key) == info->settings.end()) {
            problem_at(d.where, with_suggestion("unknown setting '" + key + "' of effect '" + name + "'",
                                                key, info->settings));
          } else {
            e.settings[key] = lua_tonumber(L, -1);
          }
          lua_pop(L, 1);
        }
      }
      s.effects.push_back(std::move(e));
    };
    lua_pushnil(L);
    while (lua_next(L, t) != 0) {
      if (lua_type(L, -2) == LUA_TNUMBER && lua_type(L, -1) == LUA_TSTRING) {
        declare(lua_tostring(L, -1), 0);
      } else if (lua_type(L, -2) == LUA_TSTRING && lua_type(L, -1) == LUA_TTABLE) {
        declare(lua_tostring(L, -2), lua_gettop(L));
      } else {
        problem_at(d.where, "effects: items must be effect names or name = { settings }");
      }
      lua_pop(L, 1);
    }
    lua_pop(L, 1);
  }
}

}  // namespace trocar::lua::detail
