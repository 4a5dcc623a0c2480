// Internal pieces shared by the scenario loader files.
#pragma once

#include <map>
#include <string>
#include <vector>

#include <lua.hpp>

#include "decl_reader.h"
#include "trocar/lua/scenario.h"

namespace trocar::lua::detail {

/// One recorded declaration call; `body` is a registry reference to its table (or function).
struct Decl {
  std::string kind;  // "tissue", ..., or "handler"
  std::string name;  // "" for unnamed declarations; handler kind for handlers
  int body = LUA_NOREF;
  SourceLine where;
};

/// Registry key of the declaration list.
inline constexpr const char* kDeclsKey = "trocar.decls";

/// Binds the declaration functions, handlers and the `sim` table into a fresh sandbox.
void bind_declarations(lua_State* L);
/// Binds one `kind "name" { ... }` declaration function (materials.lua uses `material`).
void bind_named_declaration(lua_State* L, const char* kind);
/// Binds the run-time `sim` functions (they fail outside a running procedure).
void bind_sim(lua_State* L);
/// Where the running declaration function was called from: the chunk (without '@') and line.
void caller_location(lua_State* L, const char** src, int* line);
/// Binds `asset_data(PATH)` (asset_data.cpp): a confined, data-only Lua file.
void bind_asset_data(lua_State* L, const std::string& data_root, const std::string& scenario_dir);
/// Binds `param` (scenario_params.cpp) with the host's values.
void bind_params(lua_State* L, const std::map<std::string, std::string>& given);
/// The `param` declarations the file made, in order.
std::vector<ScenarioParam> declared_params(lua_State* L);
/// A problem for each host value whose name the scenario does not declare.
void check_given_params(const std::map<std::string, std::string>& given,
                        const std::vector<ScenarioParam>& declared, const std::string& chunk_name,
                        std::vector<Problem>* problems);
/// Reads the recorded declarations in call order.
std::vector<Decl> recorded_declarations(lua_State* L);

/// What the scene pass knows about tissues, for the later passes.
struct SceneContext {
  std::string data_root;
  std::string scenario_dir;
  bool build_models = true;
  std::map<std::string, Material> library;           // materials.lua
  std::map<std::string, SourceLine> library_where;
  std::map<std::string, int> tissue_index;           // name -> index in world.tissues
  std::map<std::string, std::vector<std::int32_t>> region_nodes;  // rest node sets
  std::map<std::string, Vec3> ports;
  std::vector<Problem>* warnings = nullptr;  // LoadResult::warnings
};

/// Loads assets/materials.lua (material "name" { ... } declarations).
void load_material_library(SceneContext& ctx, std::vector<Problem>* problems, const SandboxLimits& limits);
/// Scene declarations -> scenario.world, effects, ports.
void read_scene(lua_State* L, const std::vector<Decl>& decls, SceneContext& ctx, Scenario& s,
                std::vector<Problem>* problems);
/// Procedure, handlers, scoring and trajectories.
void read_procedure(lua_State* L, const std::vector<Decl>& decls, const SceneContext& ctx,
                    Scenario& s, std::vector<Problem>* problems);

/// Splits "file:line: message" (as Lua prints errors) into a Problem.
Problem problem_from_lua_message(const std::string& message, const std::string& fallback_file);

}  // namespace trocar::lua::detail
