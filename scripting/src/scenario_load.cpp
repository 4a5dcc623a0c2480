// load_scenario(): runs the scenario file in a sandbox with the declaration functions bound, then
// reads the recorded declarations (scenario_scene.cpp, scenario_procedure.cpp).
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <new>
#include <sstream>
#include <stdexcept>

#include "scenario_internal.h"
#include "trocar/input_file.h"
#include "trocar/lua/schema.h"

namespace trocar::lua {

std::string Problem::text() const {
  if (file.empty()) return message;
  if (line <= 0) return file + ": " + message;
  return file + ":" + std::to_string(line) + ": " + message;
}

Scenario::Scenario() = default;
Scenario::~Scenario() {
  // the Lua state goes last: references in the defs die with it
  world = WorldDef{};
}
Scenario::Scenario(Scenario&&) noexcept = default;
Scenario& Scenario::operator=(Scenario&&) noexcept = default;

const TrajectoryDef* Scenario::find_trajectory(const std::string& name) const {
  for (const auto& t : trajectories)
    if (t.name == name) return &t;
  return nullptr;
}

namespace detail {

void caller_location(lua_State* L, const char** src, int* line) {
  lua_Debug ar;
  *src = "?";
  *line = 0;
  if (lua_getstack(L, 1, &ar) && lua_getinfo(L, "Sl", &ar)) {
    *src = (ar.source && ar.source[0] == '@') ? ar.source + 1 : ar.short_src;
    *line = ar.currentline;
  }
}

namespace {

void record(lua_State* L, const char* kind, const char* name, int body_index, const char* src,
            int line) {
  lua_getfield(L, LUA_REGISTRYINDEX, kDeclsKey);
  const lua_Integer n = static_cast<lua_Integer>(lua_rawlen(L, -1));
  lua_createtable(L, 0, 5);
  lua_pushstring(L, kind);
  lua_setfield(L, -2, "kind");
  lua_pushstring(L, name);
  lua_setfield(L, -2, "name");
  lua_pushvalue(L, body_index);
  lua_setfield(L, -2, "body");
  lua_pushstring(L, src);
  lua_setfield(L, -2, "file");
  lua_pushinteger(L, line);
  lua_setfield(L, -2, "line");
  lua_rawseti(L, -2, n + 1);
  lua_pop(L, 1);
}

// kind "name" { ... }: the second call; upvalues kind, name, file, line
int decl_body(lua_State* L) {
  const char* kind = lua_tostring(L, lua_upvalueindex(1));
  const char* name = lua_tostring(L, lua_upvalueindex(2));
  if (lua_type(L, 1) != LUA_TTABLE)
    return luaL_error(L, "%s '%s' needs a table: %s \"%s\" { key = value, ... }", kind, name, kind,
                      name);
  record(L, kind, name, 1, lua_tostring(L, lua_upvalueindex(3)),
         static_cast<int>(lua_tointeger(L, lua_upvalueindex(4))));
  return 0;
}

// kind "name": the first call; upvalue kind
int decl_named(lua_State* L) {
  const char* kind = lua_tostring(L, lua_upvalueindex(1));
  if (lua_type(L, 1) != LUA_TSTRING || lua_rawlen(L, 1) == 0)
    return luaL_error(L, "%s needs a name: %s \"name\" { key = value, ... }", kind, kind);
  const char* src = nullptr;
  int line = 0;
  caller_location(L, &src, &line);
  lua_pushvalue(L, lua_upvalueindex(1));
  lua_pushvalue(L, 1);
  lua_pushstring(L, src);
  lua_pushinteger(L, line);
  lua_pushcclosure(L, decl_body, 4);
  return 1;
}

// kind { ... }; upvalue kind
int decl_unnamed(lua_State* L) {
  const char* kind = lua_tostring(L, lua_upvalueindex(1));
  if (lua_type(L, 1) != LUA_TTABLE)
    return luaL_error(L, "%s needs a table: %s { key = value, ... }", kind, kind);
  const char* src = nullptr;
  int line = 0;
  caller_location(L, &src, &line);
  record(L, kind, "", 1, src, line);
  return 0;
}

// on_<kind>(function (events) ... end); upvalue the handler's name ("on_tear")
int decl_handler(lua_State* L) {
  const char* kind = lua_tostring(L, lua_upvalueindex(1));
  if (lua_type(L, 1) != LUA_TFUNCTION)
    return luaL_error(L, "%s needs a function: %s(function(events) ... end)", kind, kind);
  const char* src = nullptr;
  int line = 0;
  caller_location(L, &src, &line);
  record(L, "handler", kind, 1, src, line);
  return 0;
}

// reading an undefined global is an error with a suggestion (typos in scenarios are common)
int global_index(lua_State* L) {
  if (lua_type(L, 2) != LUA_TSTRING) return 0;
  char msg[320];
  {  // no C++ object may be alive when luaL_error jumps
    const std::string key = lua_tostring(L, 2);
    if (const char* now = renamed_handler(key)) {  // a renamed handler: the error names the new one
      const EventKindInfo* k = find_event_handler(now);
      std::snprintf(msg, sizeof msg, "'%s' was renamed '%s' (%s): write %s(function(events) ... end)",
                    key.c_str(), now, k ? k->meaning : "", now);
    } else {
      std::vector<std::string> names;
      lua_pushnil(L);
      while (lua_next(L, 1) != 0) {
        lua_pop(L, 1);
        if (lua_type(L, -1) == LUA_TSTRING) names.emplace_back(lua_tostring(L, -1));
      }
      const std::string s = suggest(key, names);
      if (s.empty())
        std::snprintf(msg, sizeof msg, "unknown name '%s'", key.c_str());
      else
        std::snprintf(msg, sizeof msg, "unknown name '%s'; did you mean '%s'?", key.c_str(), s.c_str());
    }
  }
  return luaL_error(L, "%s", msg);
}

}  // namespace

void bind_declarations(lua_State* L) {
  lua_newtable(L);
  lua_setfield(L, LUA_REGISTRYINDEX, kDeclsKey);
  lua_pushglobaltable(L);
  for (const std::string& fn : declaration_functions()) {
    const DeclSpec* spec = find_spec(fn);
    const bool named = spec && spec->named;
    lua_pushstring(L, fn.c_str());
    lua_pushcclosure(L, named ? decl_named : decl_unnamed, 1);
    lua_setfield(L, -2, fn.c_str());
  }
  for (const std::string& fn : handler_functions()) {
    lua_pushstring(L, fn.c_str());
    lua_pushcclosure(L, decl_handler, 1);
    lua_setfield(L, -2, fn.c_str());
  }
  // undefined globals are errors; the metatable is protected from the script
  lua_newtable(L);
  lua_pushcfunction(L, global_index);
  lua_setfield(L, -2, "__index");
  lua_pushboolean(L, 0);
  lua_setfield(L, -2, "__metatable");
  lua_setmetatable(L, -2);
  lua_pop(L, 1);
}

void bind_named_declaration(lua_State* L, const char* kind) {
  lua_getfield(L, LUA_REGISTRYINDEX, kDeclsKey);
  const bool have_list = lua_istable(L, -1);
  lua_pop(L, 1);
  if (!have_list) {
    lua_newtable(L);
    lua_setfield(L, LUA_REGISTRYINDEX, kDeclsKey);
  }
  lua_pushstring(L, kind);
  lua_pushcclosure(L, decl_named, 1);
  lua_setglobal(L, kind);
}

std::vector<Decl> recorded_declarations(lua_State* L) {
  std::vector<Decl> out;
  lua_getfield(L, LUA_REGISTRYINDEX, kDeclsKey);
  const int list = lua_gettop(L);
  const int n = static_cast<int>(lua_rawlen(L, list));
  for (int i = 1; i <= n; ++i) {
    lua_rawgeti(L, list, i);
    const int e = lua_gettop(L);
    Decl d;
    lua_getfield(L, e, "kind");
    d.kind = lua_tostring(L, -1);
    lua_getfield(L, e, "name");
    d.name = lua_tostring(L, -1);
    lua_getfield(L, e, "file");
    d.where.file = lua_tostring(L, -1);
    lua_getfield(L, e, "line");
    d.where.line = static_cast<int>(lua_tointeger(L, -1));
    lua_pop(L, 4);
    lua_getfield(L, e, "body");
    d.body = luaL_ref(L, LUA_REGISTRYINDEX);
    lua_pop(L, 1);
    out.push_back(std::move(d));
  }
  lua_pop(L, 1);
  return out;
}

Problem problem_from_lua_message(const std::string& message, const std::string& fallback_file) {
  // "file:line: text" (file may contain ':' only in odd paths; take the last "name:digits: ")
  const std::size_t sep = message.find(": ");
  if (sep != std::string::npos) {
    const std::size_t colon = message.rfind(':', sep - 1);
    if (colon != std::string::npos && colon + 1 < sep) {
      const std::string digits = message.substr(colon + 1, sep - colon - 1);
      if (!digits.empty() && digits.size() <= 9 && digits.find_first_not_of("0123456789") == std::string::npos)
        return Problem{message.substr(0, colon), std::atoi(digits.c_str()), message.substr(sep + 2)};
    }
  }
  return Problem{fallback_file, 0, message};
}

}  // namespace detail

std::string find_data_root(const std::string& start) {
  namespace fs = std::filesystem;
  std::error_code ec;
  fs::path p = fs::path(start);
  if (!fs::is_directory(p, ec)) p = p.parent_path();
  if (p.empty()) p = ".";
  for (int i = 0; i < 12; ++i) {
    if (fs::exists(p / "assets" / "materials.lua", ec)) return p.lexically_normal().generic_string();
    const fs::path up = (p / "..").lexically_normal();
    if (fs::equivalent(up, p, ec)) break;
    p = up;
    if (p.empty()) p = "..";
  }
  if (const char* env = std::getenv("TROCAR_DATA_DIR"); env && *env) return env;
  return "";
}

namespace {

LoadResult load_impl(const std::string& code, const std::string& chunk_name,
                     const std::string& locate_from, const LoadOptions& options) {
  LoadResult out;
  auto s = std::make_unique<Scenario>();
  s->display_path = chunk_name;
  s->data_root = options.data_root.empty() ? find_data_root(locate_from) : options.data_root;
  const std::string libdir = s->data_root.empty() ? "" : s->data_root + "/scenarios/lib";
  s->sandbox_ = std::make_unique<Sandbox>(options.limits, libdir);
  lua_State* L = s->sandbox_->state();
  if (!L) {
    out.problems.push_back({chunk_name, 0, "could not create a Lua state"});
    return out;
  }
  detail::bind_declarations(L);
  detail::bind_sim(L);
  detail::bind_params(L, options.params);
  detail::bind_asset_data(L, s->data_root, std::filesystem::path(locate_from).parent_path().generic_string());

  // run the file: it records declarations (and reads its parameters)
  Result<void> r = s->sandbox_->run_string(code, chunk_name);
  if (!r.ok()) {
    out.problems.push_back(detail::problem_from_lua_message(r.error().message(), chunk_name));
    return out;
  }
  s->params = detail::declared_params(L);
  detail::check_given_params(options.params, s->params, chunk_name, &out.problems);

  detail::SceneContext ctx;
  ctx.data_root = s->data_root;
  ctx.scenario_dir = std::filesystem::path(locate_from).parent_path().generic_string();
  ctx.build_models = options.build_models;
  ctx.warnings = &out.warnings;
  if (s->data_root.empty()) {
    out.problems.push_back({chunk_name, 0,
                            "cannot find the data folder (assets/materials.lua) above the scenario;"
                            " set TROCAR_DATA_DIR"});
  } else {
    detail::load_material_library(ctx, &out.problems, options.limits);
  }

  s->sandbox_->set_unlimited_memory(true);
  const std::vector<detail::Decl> decls = detail::recorded_declarations(L);
  detail::read_scene(L, decls, ctx, *s, &out.problems);
  detail::read_procedure(L, decls, ctx, *s, &out.problems);
  for (const detail::Decl& d : decls) luaL_unref(L, LUA_REGISTRYINDEX, d.body);
  s->sandbox_->set_unlimited_memory(false);
  lua_settop(L, 0);

  if (out.problems.empty()) out.scenario = std::move(s);
  return out;
}

}  // namespace

namespace {

// out-of-memory anywhere in loading (a lattice too large for this machine, a huge mesh) is a
// content error, never an abort
template <typename Fn>
LoadResult guarded(const std::string& where, Fn&& fn) {
  try {
    return fn();
  } catch (const std::bad_alloc&) {
    LoadResult out;
    out.problems.push_back({where, 0, "not enough memory to load the scenario (a tissue or mesh too "
                                      "large for this machine?)"});
    return out;
  } catch (const std::length_error&) {
    LoadResult out;
    out.problems.push_back({where, 0, "a tissue or mesh is too large to build"});
    return out;
  }
}

}  // namespace

LoadResult load_scenario(const std::string& path, const LoadOptions& options) {
  return guarded(path, [&] {
    auto code = read_input_file(path, kMaxScriptBytes, "scenario file");
    if (!code.ok()) {
      LoadResult out;
      out.problems.push_back({path, 0, code.error().what});
      return out;
    }
    LoadResult r = load_impl(code.value(), path, path, options);
    if (r.scenario) r.scenario->path = path;
    return r;
  });
}

LoadResult load_scenario_string(const std::string& code, const std::string& chunk_name,
                                const LoadOptions& options) {
  return guarded(chunk_name, [&] {
    return load_impl(code, chunk_name,
                     options.data_root.empty() ? chunk_name : options.data_root + "/x", options);
  });
}

}  // namespace trocar::lua
