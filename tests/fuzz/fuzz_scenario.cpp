// Fuzz target: the scenario loader (scripting/src/scenario_load.cpp and the declaration readers)
// on Lua text, in the sandbox, with the shipped data folder (assets/materials.lua, scenarios/lib).
// Tight limits keep each input fast; models are not built (the builders have their own tests).
#include <cstddef>
#include <cstdint>
#include <string>

#include "trocar/lua/scenario.h"

#ifndef TROCAR_SOURCE_DIR
#error "TROCAR_SOURCE_DIR must name the source tree (the data folder)"
#endif

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size > (1u << 16)) return 0;
  const std::string code(reinterpret_cast<const char*>(data), size);
  trocar::lua::LoadOptions opt;
  opt.data_root = TROCAR_SOURCE_DIR;
  opt.build_models = false;
  opt.limits.memory_bytes = 16u << 20;
  opt.limits.instruction_budget = 2'000'000;
  opt.limits.callback_seconds = 2.0;
  opt.limits.session_seconds = 4.0;
  trocar::lua::LoadResult r = trocar::lua::load_scenario_string(code, "fuzz.lua", opt);
  for (const auto& p : r.problems) (void)p.text();
  return 0;
}
