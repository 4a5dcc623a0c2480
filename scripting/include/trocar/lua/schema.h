// The declaration schema: every declaration a scenario can make, with its keys.
//
// One table drives three things: the checks in load_scenario() (unknown keys with a suggestion,
// missing required keys), the reference in docs/authoring.md (a test compares the two), and the
// list of declaration functions bound into the scenario's Lua state. The numeric ranges come from
// the engine's bounds table (trocar/def_limits.h, see key_bound()), which create_world() checks too.
#pragma once

#include <string>
#include <vector>

#include "trocar/def_limits.h"

namespace trocar::lua {

struct KeySpec {
  const char* name;
  const char* type;  // "number", "integer", "string", "boolean", "vec3", "table", "function", ...
  bool required;
  const char* doc;   // one line, with units
};

struct DeclSpec {
  /// Declaration function ("tissue") or nested table ("tissue.grid", "step.fail[]").
  const char* kind;
  /// True for `kind "name" { ... }` declarations.
  bool named;
  std::vector<KeySpec> keys;
};

/// Every declaration and nested table, in reference order.
const std::vector<DeclSpec>& declaration_specs();
/// nullptr if unknown.
const DeclSpec* find_spec(const std::string& kind);
/// The bound (trocar/def_limits.h) the loader reads `key` of `kind` against, or nullptr if the key
/// has none there (strings, names, or a loader-only range given in the key's doc). For a vec3 it
/// bounds each component. docs/authoring.md lists these ranges; a test compares them.
const Bound* key_bound(const std::string& kind, const std::string& key);
/// Names of the top-level declaration functions (scenario, tissue, ...).
std::vector<std::string> declaration_functions();
/// Names of the handler registration functions (on_contact, ...).
std::vector<std::string> handler_functions();
/// Names of the run-time query functions in the `sim` table (time, tip, ...).
std::vector<std::string> sim_functions();

/// Levenshtein distance.
int edit_distance(const std::string& a, const std::string& b);
/// The closest candidate within a distance that scales with the word length, or "".
std::string suggest(const std::string& word, const std::vector<std::string>& candidates);

}  // namespace trocar::lua
