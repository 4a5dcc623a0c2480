// asset_data(PATH): a data-only Lua file (a table, e.g. an anatomy manifest written by
// `trocar asset build`) read while the scenario runs.
//
// The path is confined like mesh paths (asset_paths.h: the data folder or the scenario's own
// tree, no '..', no absolute paths), the file is capped at kMaxDataBytes, loaded as text only (no
// bytecode) and run in an empty environment: it can build tables from literals and nothing else
// (no functions of the sandbox, no globals). It runs under the scenario's instruction and memory
// budget. Returns the chunk's value.
#include <cstdio>
#include <cstring>
#include <string>

#include "asset_paths.h"
#include "scenario_internal.h"
#include "trocar/input_file.h"

namespace trocar::lua::detail {

namespace {

constexpr const char* kDataRootKey = "trocar.asset_data.root";
constexpr const char* kScenarioDirKey = "trocar.asset_data.scenario_dir";
constexpr std::size_t kMaxDataBytes = std::size_t{2} << 20;  // an anatomy manifest is ~20 KB

// Reads the confined file onto the Lua stack as a string; on failure writes the message into
// `err` (no C++ object outlives this function, so the caller may raise a Lua error).
bool push_file_text(lua_State* L, const char* rel, char* err, std::size_t err_size, std::string* chunk) {
  lua_getfield(L, LUA_REGISTRYINDEX, kDataRootKey);
  lua_getfield(L, LUA_REGISTRYINDEX, kScenarioDirKey);
  const std::string root = lua_isstring(L, -2) ? lua_tostring(L, -2) : "";
  const std::string dir = lua_isstring(L, -1) ? lua_tostring(L, -1) : "";
  lua_pop(L, 2);
  auto path = resolve_asset_path(rel, root, dir, root, kMaxDataBytes, "data file");
  if (!path.ok()) {
    std::snprintf(err, err_size, "asset_data: %s", path.error().message().c_str());
    return false;
  }
  auto text = read_input_file(path.value(), kMaxDataBytes, "data file");
  if (!text.ok()) {
    std::snprintf(err, err_size, "asset_data: %s", text.error().what.c_str());
    return false;
  }
  lua_pushlstring(L, text->data(), text->size());
  chunk->assign(1, '@');  // not "@" + std::string(rel): GCC 12's false -Wrestrict (bug 105329)
  chunk->append(rel);
  return true;
}

int asset_data(lua_State* L) {
  if (lua_type(L, 1) != LUA_TSTRING) return luaL_error(L, "asset_data needs a path: asset_data(\"assets/...\")");
  char err[512] = {};
  char chunk[300] = {};
  {
    std::string name;
    if (push_file_text(L, lua_tostring(L, 1), err, sizeof err, &name))
      std::snprintf(chunk, sizeof chunk, "%s", name.c_str());
  }
  if (err[0] != '\0') return luaL_error(L, "%s", err);
  std::size_t len = 0;
  const char* text = lua_tolstring(L, -1, &len);
  if (luaL_loadbufferx(L, text, len, chunk, "t") != LUA_OK) return lua_error(L);  // syntax: file:line
  lua_newtable(L);  // the empty environment
  if (lua_setupvalue(L, -2, 1) == nullptr) lua_pop(L, 1);
  lua_call(L, 0, 1);
  return 1;
}

}  // namespace

void bind_asset_data(lua_State* L, const std::string& data_root, const std::string& scenario_dir) {
  lua_pushstring(L, data_root.c_str());
  lua_setfield(L, LUA_REGISTRYINDEX, kDataRootKey);
  lua_pushstring(L, scenario_dir.c_str());
  lua_setfield(L, LUA_REGISTRYINDEX, kScenarioDirKey);
  lua_pushcfunction(L, asset_data);
  lua_setglobal(L, "asset_data");
}

}  // namespace trocar::lua::detail
