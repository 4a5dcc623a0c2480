// trocar inspect SCENARIO.lua [--param K=V ...] [--json]: what a scenario builds, without running
// it.
//
// Loads and builds the scenario exactly as `run` would (tissue models parameterized), then lists
// its parameters, tissues (model, material, nodes, springs, triangles, tetrahedra, mass; a tissue
// whose every node is fixed is listed as a rigid body),
// attachments, regions with their kind, instruments and ports, the camera, effects, steps and
// trajectories. --json prints one object (keys documented in docs/authoring.md, "trocar inspect").
#include <cstdio>
#include <string>
#include <vector>

#include "args.h"
#include "command.h"
#include "json_text.h"
#include "param_flags.h"
#include "trocar/lua/scenario.h"
#include "trocar/text_escape.h"
#include "trocar/tissue_model.h"

// GCC 12 reports a false -Wrestrict on "literal" + std::string&& (GCC bug 105329); the JSON below
// is built that way throughout.
#if defined(__GNUC__) && !defined(__clang__) && __GNUC__ == 12
#pragma GCC diagnostic ignored "-Wrestrict"
#endif

namespace trocar::app {
namespace {

std::string q(const std::string& s) {
  std::string o;
  o.reserve(s.size() + 2);
  o += '"';
  o += json_escape(s);
  o += '"';
  return o;
}
std::string vec(const Vec3& v) {
  std::string o = "[";
  o += json_number(v.x);
  o += ',';
  o += json_number(v.y);
  o += ',';
  o += json_number(v.z);
  o += ']';
  return o;
}
const char* shape_name(RegionShape s) {
  switch (s) {
    case RegionShape::kNodes:
      return "nodes";
    case RegionShape::kBox:
      return "box";
    case RegionShape::kSphere:
      return "sphere";
  }
  return "unknown";
}

struct TissueFacts {
  std::size_t nodes = 0, fixed = 0, springs = 0, triangles = 0, tetrahedra = 0;
  double mass = 0.0;  // kg
};
TissueFacts facts(const TissueDef& t) {
  TissueFacts f;
  f.nodes = t.model.node_rest_pos.size();
  for (NodeKind k : t.model.node_kind) f.fixed += k != NodeKind::kFree ? 1 : 0;
  f.springs = t.model.spring_nodes.size();
  f.triangles = t.model.surface_triangles.size();
  f.tetrahedra = t.model.tetrahedra.size();
  f.mass = total_mass(t.model);
  return f;
}

std::string to_json(const lua::Scenario& s) {
  std::string o = "{";
  o += "\"scenario\":{\"name\":" + q(s.info.name) + ",\"title\":" + q(s.info.title) +
       ",\"version\":" + q(s.info.version) + ",\"dt\":" + json_number(s.info.dt) +
       ",\"duration\":" + json_number(s.info.duration) + ",\"gravity\":" + vec(s.world.gravity) +
       "}";
  o += ",\"params\":[";
  for (std::size_t i = 0; i < s.params.size(); ++i) {
    const lua::ScenarioParam& p = s.params[i];
    o += i ? "," : "";
    o += "{\"name\":" + q(p.name) + ",\"type\":" + q(p.type) + ",\"value\":" + q(p.value) +
         ",\"default\":" + q(p.default_value) + ",\"given\":" + (p.given ? "true" : "false") +
         ",\"choices\":[";
    for (std::size_t k = 0; k < p.choices.size(); ++k) o += (k ? "," : "") + q(p.choices[k]);
    o += "],\"min\":" + json_number(p.min) + ",\"max\":" + json_number(p.max) +
         ",\"description\":" + q(p.description) + "}";
  }
  o += "],\"tissues\":[";
  for (std::size_t i = 0; i < s.world.tissues.size(); ++i) {
    const TissueDef& t = s.world.tissues[i];
    const TissueFacts f = facts(t);
    const auto m = s.materials.find(t.name);
    const auto model = s.models.find(t.name);
    o += i ? "," : "";
    o += "{\"name\":" + q(t.name) +
         ",\"model\":" + q(model == s.models.end() ? "" : model->second) +
         ",\"integrator\":" + q(integrator_name(t.settings.integrator)) +
         ",\"substeps\":" + std::to_string(t.settings.substeps) +
         ",\"nodes\":" + std::to_string(f.nodes) + ",\"fixed_nodes\":" + std::to_string(f.fixed) +
         ",\"springs\":" + std::to_string(f.springs) +
         ",\"triangles\":" + std::to_string(f.triangles) +
         ",\"tetrahedra\":" + std::to_string(f.tetrahedra) + ",\"mass\":" + json_number(f.mass) +
         ",\"rigid\":" + (f.nodes > 0 && f.fixed == f.nodes ? "true" : "false");
    if (m != s.materials.end())
      o += ",\"material\":{\"name\":" + q(m->second.name) +
           ",\"E\":" + json_number(m->second.young_modulus) +
           ",\"nu\":" + json_number(m->second.poisson_ratio) +
           ",\"density\":" + json_number(m->second.density) +
           ",\"thickness\":" + json_number(m->second.thickness) + "}";
    o += "}";
  }
  // rigid anatomy (bone, ligament) is a tissue whose every node is fixed: it collides, never moves
  o += "],\"rigid_bodies\":[";
  bool first = true;
  for (const TissueDef& t : s.world.tissues) {
    const TissueFacts f = facts(t);
    if (f.nodes == 0 || f.fixed != f.nodes) continue;
    o += (first ? "" : ",") + q(t.name);
    first = false;
  }
  o += "]";
  o += ",\"attachments\":[";
  for (std::size_t i = 0; i < s.world.attachments.size(); ++i) {
    const TissueAttachmentDef& a = s.world.attachments[i];
    o += (i ? "," : "") + std::string("{\"name\":") + q(a.name) + ",\"a\":" + q(a.tissue_a) +
         ",\"b\":" + q(a.tissue_b) + ",\"pairs\":" + std::to_string(a.node_pairs.size()) + "}";
  }
  o += "],\"regions\":[";
  for (std::size_t i = 0; i < s.world.regions.size(); ++i) {
    const RegionDef& r = s.world.regions[i];
    o += (i ? "," : "") + std::string("{\"name\":") + q(r.name) +
         ",\"kind\":" + q(region_kind_name(r.kind)) +
         ",\"label\":" + q(r.label.empty() ? r.name : r.label) + ",\"tissue\":" + q(r.tissue) +
         ",\"shape\":" + q(shape_name(r.shape));
    if (r.shape == RegionShape::kBox)
      o += ",\"min\":" + vec(r.box_min) + ",\"max\":" + vec(r.box_max);
    if (r.shape == RegionShape::kSphere)
      o += ",\"center\":" + vec(r.center) + ",\"radius\":" + json_number(r.radius);
    if (r.shape == RegionShape::kNodes) o += ",\"nodes\":" + std::to_string(r.nodes.size());
    o += "}";
  }
  o += "],\"instruments\":[";
  for (std::size_t i = 0; i < s.world.instruments.size(); ++i) {
    const InstrumentDef& d = s.world.instruments[i];
    o += (i ? "," : "") + std::string("{\"name\":") + q(d.name) +
         ",\"kind\":" + q(instrument_kind_name(d.kind)) + ",\"port\":" + vec(d.port) +
         ",\"shaft_length\":" + json_number(d.shaft_length) +
         ",\"shaft_radius\":" + json_number(d.shaft_radius) +
         ",\"jaw_length\":" + json_number(d.jaw_length) + "}";
  }
  o += "],\"ports\":[";
  for (std::size_t i = 0; i < s.ports.size(); ++i) o += (i ? "," : "") + q(s.ports[i]);
  o += "],\"camera\":";
  const CameraDef& c = s.world.camera;
  o += c.present ? "{\"port\":" + vec(c.port) + ",\"direction\":" + vec(c.direction) +
                       ",\"up\":" + vec(c.up) + ",\"scope_angle\":" + json_number(c.scope_angle) +
                       ",\"fov\":" + json_number(c.fov) + "}"
                 : std::string("null");
  o += ",\"effects\":[";
  for (std::size_t i = 0; i < s.effects.size(); ++i) o += (i ? "," : "") + q(s.effects[i].name);
  o += "],\"steps\":[";
  for (std::size_t i = 0; i < s.procedure.steps.size(); ++i)
    o += (i ? "," : "") + std::string("{\"name\":") + q(s.procedure.steps[i].name) +
         ",\"instruction\":" + q(s.procedure.steps[i].instruction) + "}";
  o += "],\"trajectories\":[";
  for (std::size_t i = 0; i < s.trajectories.size(); ++i)
    o += (i ? "," : "") + q(s.trajectories[i].name);
  o += "],\"scored\":" + std::string(s.scoring.declared ? "true" : "false") + "}";
  return o;
}

void print_text(const lua::Scenario& s) {
  auto e = [](const std::string& t) { return escape_control(t); };
  std::printf("scenario %s (version %s): %s\n", e(s.info.name).c_str(), e(s.info.version).c_str(),
              e(s.info.title).c_str());
  std::printf("  dt %.3g s, duration %.0f s\n", s.info.dt, s.info.duration);
  if (!s.params.empty()) std::printf("\nparameters\n");
  for (const lua::ScenarioParam& p : s.params) {
    std::string choices;
    for (const std::string& c : p.choices) choices += (choices.empty() ? "" : "|") + c;
    std::printf("  %-16s = %-12s (%s%s%s; default %s)%s%s\n", e(p.name).c_str(), e(p.value).c_str(),
                p.type.c_str(), choices.empty() ? "" : ": ", e(choices).c_str(),
                e(p.default_value).c_str(), p.description.empty() ? "" : "  ",
                e(p.description).c_str());
  }
  std::printf(
      "\ntissues                  model        nodes  fixed  springs  triangles  tets   mass (g)  "
      "material\n");
  for (const TissueDef& t : s.world.tissues) {
    const TissueFacts f = facts(t);
    const auto m = s.materials.find(t.name);
    const auto model = s.models.find(t.name);
    std::printf("  %-22s %-12s %6zu %6zu %8zu %10zu %5zu %10.2f  %s\n", e(t.name).c_str(),
                model == s.models.end() ? "" : e(model->second).c_str(), f.nodes, f.fixed,
                f.springs, f.triangles, f.tetrahedra, f.mass * 1e3,
                m == s.materials.end() ? "" : e(m->second.name).c_str());
  }
  if (!s.world.attachments.empty()) std::printf("\nattachments\n");
  for (const TissueAttachmentDef& a : s.world.attachments)
    std::printf("  %-22s %s - %s, %zu node pairs\n", e(a.name).c_str(), e(a.tissue_a).c_str(),
                e(a.tissue_b).c_str(), a.node_pairs.size());
  if (!s.world.regions.empty()) std::printf("\nregions\n");
  for (const RegionDef& r : s.world.regions)
    std::printf("  %-22s %-9s %-7s %s%s%s\n", e(r.name).c_str(), region_kind_name(r.kind),
                shape_name(r.shape), r.tissue.empty() ? "" : ("on " + e(r.tissue)).c_str(),
                r.label.empty() ? "" : "  ", e(r.label).c_str());
  std::printf("\ninstruments\n");
  for (const InstrumentDef& d : s.world.instruments)
    std::printf("  %-22s %-8s port (%.3f, %.3f, %.3f) m\n", e(d.name).c_str(),
                instrument_kind_name(d.kind), d.port.x, d.port.y, d.port.z);
  const CameraDef& c = s.world.camera;
  if (c.present)
    std::printf("\ncamera at (%.3f, %.3f, %.3f) m, %.0f degree scope, %.0f degree field of view\n",
                c.port.x, c.port.y, c.port.z, c.scope_angle * 57.29577951308232,
                c.fov * 57.29577951308232);
  std::string effects;
  for (const lua::EffectDecl& x : s.effects) effects += (effects.empty() ? "" : ", ") + x.name;
  std::printf("\neffects: %s\n", effects.empty() ? "none" : e(effects).c_str());
  std::printf("steps: %zu, trajectories: %zu, %s\n", s.procedure.steps.size(),
              s.trajectories.size(), s.scoring.declared ? "scored" : "not scored");
}

int run_inspect(const std::vector<std::string>& argv) {
  Args args("inspect", {"--json"}, {"--data", "--param"});
  if (!args.parse(argv)) return usage_error("inspect", args.error());
  if (args.positional().size() != 1)
    return usage_error("inspect", "expected exactly one scenario file");
  const std::string path = args.positional()[0];
  lua::LoadOptions opt;
  opt.data_root = args.get_or("--data", "");
  if (std::string why = collect_params(args, &opt.params); !why.empty())
    return usage_error("inspect", why);
  const lua::LoadResult r = lua::load_scenario(path, opt);
  if (!r.ok()) {
    for (const auto& p : r.problems) std::fprintf(stderr, "%s\n", escape_control(p.text()).c_str());
    std::fprintf(stderr, "%s: %zu problem%s\n", escape_control(path).c_str(), r.problems.size(),
                 r.problems.size() == 1 ? "" : "s");
    return kExitFailure;
  }
  if (args.has("--json"))
    std::printf("%s\n", to_json(*r.scenario).c_str());
  else
    print_text(*r.scenario);
  return kExitOk;
}

CommandRegistration reg{
    "inspect", "list what a scenario builds: parameters, tissues, regions, instruments",
    "usage: trocar inspect SCENARIO.lua [--param K=V ...] [--data DIR] [--json]\n\n"
    "Loads and builds the scenario as `run` does (nothing is simulated) and lists its\n"
    "parameters (with their choices), tissues (model, material, nodes, springs,\n"
    "triangles, tetrahedra, mass), attachments, regions with their kind (plain,\n"
    "landmark, danger, defect, mpo), instruments, ports, camera, effects, steps and\n"
    "trajectories. Exit 1 with every problem listed if it does not load.\n"
    "  --param K=V  a value for the scenario's `param \"K\"` (repeatable)\n"
    "  --data DIR   folder holding assets/ and scenarios/\n"
    "  --json       one JSON object (keys: docs/authoring.md, trocar inspect)",
    &run_inspect};

}  // namespace
}  // namespace trocar::app
