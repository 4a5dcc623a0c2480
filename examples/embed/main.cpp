// A host that embeds the Trocar engine: build a world (from a scenario file, or from defs in
// code), step it at 1 kHz while pushing the first instrument into the tissue, read the instrument
// force, save the world state and show that restoring it reproduces the next steps bit for bit.
#include <cstdio>
#include <vector>

#include "trocar/mesh_builders.h"
#include "trocar/parameterize.h"
#include "trocar/world.h"
#include "trocar/world_state.h"
#if EMBED_WITH_SCENARIOS
#include "trocar/lua/scenario.h"
#endif

// A 10 x 10 cm preloaded sheet pinned at its border, and a grasper above its centre.
trocar::Result<trocar::WorldDef> sheet_world() {
  auto grid = trocar::build_grid({.nx = 21, .ny = 21, .dx = 0.005, .dy = 0.005, .flexion = true});
  if (!grid) return grid.error();
  trocar::TissueDef sheet{.name = "sheet", .model = std::move(grid.value())};
  const trocar::Material peritoneum{"peritoneum", 0.1e6, 0.25, 1000.0, 0.0005, 40.0, 0.4};
  if (auto p = trocar::parameterize(sheet.model, peritoneum, trocar::Scheme::kWangCh5); !p) return p.error();
  for (std::int32_t i = 0; i < 21; ++i)  // pin the four edges
    for (std::int32_t n : {i, 20 * 21 + i, i * 21, i * 21 + 20}) sheet.model.node_kind[n] = trocar::NodeKind::kPinned;
  sheet.settings.integrator = trocar::Integrator::kImplicitEuler;
  trocar::WorldDef def;
  def.tissues.push_back(std::move(sheet));
  def.instruments.push_back({.name = "grasper", .port = {0.05, 0.05, 0.15}, .initial_tip = {0.05, 0.05, 0.01}});
  return def;
}

int main(int argc, char** argv) {
  trocar::Result<trocar::WorldDef> def = sheet_world();
#if EMBED_WITH_SCENARIOS
  std::unique_ptr<trocar::lua::Scenario> scenario;  // its WorldDef, when a file is given
  if (argc > 1) {
    auto loaded = trocar::lua::load_scenario(argv[1]);
    if (!loaded.ok()) return std::fprintf(stderr, "%s\n", loaded.problems.front().text().c_str()), 1;
    def = std::move(loaded.scenario->world);
  }
#endif
  if (!def) return std::fprintf(stderr, "%s\n", def.error().message().c_str()), 1;
  auto world = trocar::create_world(std::move(def.value()));
  if (!world) return std::fprintf(stderr, "%s\n", world.error().message().c_str()), 1;
  const trocar::InstrumentId tool = world->instrument_at(0);
  const trocar::Vec3 start = world->instrument_tip(tool);

  // the host owns the loop: 1 kHz, the tip pushed 1.5 cm down over the first 0.5 s
  auto step_to = [&](int ms) {
    const double depth = 0.015 * (ms < 500 ? ms / 500.0 : 1.0);
    world->set_instrument_input(tool, world->input_for_tip(tool, start + trocar::Vec3{0, 0, -depth}));
    world->step(1e-3);
  };
  for (int ms = 0; ms < 600; ++ms) step_to(ms);
  const trocar::Vec3 f = world->instrument_force(tool);
  std::printf("t = %.3f s, instrument force (%.4f, %.4f, %.4f) N\n", world->time(), f.x, f.y, f.z);

  // save, run ahead, restore, run the same steps again: the state hashes must agree exactly
  const trocar::WorldState saved = world->save_state();
  std::vector<std::uint64_t> first;
  for (int ms = 600; ms < 700; ++ms) step_to(ms), first.push_back(world->state_hash());
  if (auto r = world->restore_state(saved); !r) return std::fprintf(stderr, "%s\n", r.error().message().c_str()), 1;
  for (int ms = 600; ms < 700; ++ms)
    if (step_to(ms), world->state_hash() != first[static_cast<std::size_t>(ms - 600)])
      return std::fprintf(stderr, "restore diverged at step %d\n", ms), 1;
  std::printf("restored state reproduces the next steps bit for bit (%zu steps)\n", first.size());
  return 0;
}
