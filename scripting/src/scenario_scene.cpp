// Scene declarations -> trocar::WorldDef: the order of the passes, the scenario {} header and the
// helpers the per-declaration readers share (scene_readers.h). Every problem is collected;
// nothing is simulated.
#include "scene_readers.h"

namespace trocar::lua::detail {

std::string quoted(const std::string& kind, const std::string& name) { return kind + " '" + name + "'"; }

std::string with_suggestion(const std::string& msg, const std::string& word,
                            const std::vector<std::string>& candidates) {
  const std::string s = suggest(word, candidates);
  return s.empty() ? msg : msg + "; did you mean '" + s + "'?";
}

namespace {

bool in_box(const Vec3& p, const Vec3& lo, const Vec3& hi) {
  return p.x >= lo.x && p.x <= hi.x && p.y >= lo.y && p.y <= hi.y && p.z >= lo.z && p.z <= hi.z;
}

}  // namespace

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

TissueModel* ScenePass::tissue_model(const std::string& name) const {
  auto it = ctx.tissue_index.find(name);
  if (it == ctx.tissue_index.end()) return nullptr;
  TissueModel& m = s.world.tissues[static_cast<std::size_t>(it->second)].model;
  return m.node_count() > 0 ? &m : nullptr;
}

std::vector<std::string> ScenePass::tissue_names() const { return keys_of(ctx.tissue_index); }
std::vector<std::string> ScenePass::region_names() const { return keys_of(regions); }

void read_scenario_header(ScenePass& p, const Decl& d) {
  Scenario& s = p.s;
  WorldDef& w = s.world;
  lua_rawgeti(p.L, LUA_REGISTRYINDEX, d.body);
  DeclReader r(p.L, -1, "scenario", "scenario", d.where, p.problems);
  s.info.name = r.string("name");
  s.info.title = r.string("title", s.info.name);
  s.info.version = r.string("version", "1");
  s.info.description = r.string("description");
  s.info.dt = r.number_in("dt", 1e-3, 0.0, true, 0.1, false);
  s.info.duration = r.positive("duration", 600.0);
  w.gravity = r.bounded_vec3("gravity", w.gravity, limits::world.gravity);
  w.max_tool_travel = r.bounded("max_tool_travel", w.max_tool_travel, limits::world.max_tool_travel);
  s.procedure.check_interval = r.non_negative("check_interval", 0.0);
  lua_pop(p.L, 1);
}

void read_scene(lua_State* L, const std::vector<Decl>& decls, SceneContext& ctx, Scenario& s,
                std::vector<Problem>* problems) {
  ScenePass p{L, decls, ctx, s, problems, {}, {}, {}};
  auto each = [&](const char* kind, auto&& fn) {
    for (std::size_t i = 0; i < decls.size(); ++i)
      if (decls[i].kind == kind) fn(decls[i], i);
  };

  // scenario {}: exactly one
  int headers = 0;
  each("scenario", [&](const Decl& d, std::size_t) {
    if (++headers > 1) p.problem_at(d.where, "scenario {} is declared more than once");
    else read_scenario_header(p, d);
  });
  if (headers == 0)
    problems->push_back(Problem{s.display_path, 0, "missing scenario { name = \"...\" } declaration"});

  // regions first (tissues' fixed lists refer to them), geometry only; then the tissues; then the
  // regions into the world with their node sets, and the tissues' fixed nodes
  each("region", [&](const Decl& d, std::size_t) { read_region(p, d); });
  each("tissue", [&](const Decl& d, std::size_t i) { read_tissue(p, d, i); });
  for (const auto& [name, rd] : p.regions) place_region(p, name, rd);
  for (const auto& [tissue, di] : p.fixed_decl) read_fixed(p, tissue, decls[static_cast<std::size_t>(di)]);

  each("attachment", [&](const Decl& d, std::size_t) { read_attachment(p, d); });
  each("port", [&](const Decl& d, std::size_t) { read_port(p, d); });
  each("instrument", [&](const Decl& d, std::size_t) { read_instrument(p, d); });
  int cameras = 0;
  each("camera", [&](const Decl& d, std::size_t) { read_camera(p, d, ++cameras > 1); });
  each("effects", [&](const Decl& d, std::size_t) { read_effects(p, d); });
}

}  // namespace trocar::lua::detail
