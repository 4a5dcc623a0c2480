// Helpers shared by the Lua tests.
#pragma once

#include <string>

#include "trocar/lua/scenario.h"

namespace trocar::lua::test {

inline LoadOptions options() {
  LoadOptions o;
  o.data_root = TROCAR_SOURCE_DIR;
  return o;
}

inline LoadResult load(const std::string& code, const std::string& name = "t.lua") {
  return load_scenario_string(code, name, options());
}

inline std::string all_problems(const LoadResult& r) {
  std::string s;
  for (const Problem& p : r.problems) s += p.text() + "\n";
  return s;
}

inline bool contains(const std::string& s, const std::string& part) {
  return s.find(part) != std::string::npos;
}

/// A small valid scene: a 3x3x2 block and one step.
inline const char* kMinimal = R"lua(scenario { name = "minimal" }
tissue "wall" { material = "abdominal-wall", model = "wang-ch7", cubic = { nx = 3, ny = 3, nz = 2, spacing = 0.01 } }
step "s" { instruction = "nothing to do", done = function() return true end }
)lua";

}  // namespace trocar::lua::test
