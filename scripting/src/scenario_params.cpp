// Scenario parameters: `local defect = param "defect" { default = "indirect", choices = {...} }`.
//
// Unlike the other declarations, a parameter is read while the file runs, because the scene it
// builds depends on it (which defect, which side). The value comes from the host
// (LoadOptions::params, `trocar run --param defect=direct`) or the declared default; it is checked
// against the declaration (choices for strings, [min, max] for numbers) and returned with the
// default's type. Every declaration is kept for `trocar inspect` and stored with the session.
#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>

#include "scenario_internal.h"
#include "scene_readers.h"
#include "trocar/lua/schema.h"

namespace trocar::lua::detail {

constexpr std::size_t kMaxNameBytes = 32;
constexpr std::size_t kMaxValueBytes = 64;

namespace {

constexpr const char* kGivenKey = "trocar.params.given";        // name -> text from the host
constexpr const char* kDeclaredKey = "trocar.params.declared";  // array of declaration records
constexpr int kMaxParams = 64;
constexpr int kMaxChoices = 32;

// Raises `msg` as a Lua error; luaL_error prefixes the calling chunk's file:line (the line of the
// `param` declaration). No C++ object with a destructor may be alive in the caller when this runs
// (luaL_error jumps), so the callers format into fixed buffers.
[[noreturn]] int raise(lua_State* L, const char* msg) {
  luaL_error(L, "%s", msg);
  std::abort();  // not reached: luaL_error does not return
}

bool parse_bool(const char* text, bool* out) {
  if (std::strcmp(text, "true") == 0 || std::strcmp(text, "1") == 0) return *out = true, true;
  if (std::strcmp(text, "false") == 0 || std::strcmp(text, "0") == 0) return *out = false, true;
  return false;
}

// Pushes the value of `text` converted to the type of the default (at index `def`), or returns
// false. Numbers must be finite.
bool push_converted(lua_State* L, int def, const char* text) {
  switch (lua_type(L, def)) {
    case LUA_TSTRING:
      lua_pushstring(L, text);
      return true;
    case LUA_TBOOLEAN: {
      bool b = false;
      if (!parse_bool(text, &b)) return false;
      lua_pushboolean(L, b);
      return true;
    }
    case LUA_TNUMBER: {
      if (lua_stringtonumber(L, text) == 0) return false;
      if (!std::isfinite(lua_tonumber(L, -1))) {
        lua_pop(L, 1);
        return false;
      }
      return true;
    }
    default:
      return false;
  }
}

// param "name" { ... }: the second call; upvalues name, file, line
int param_body(lua_State* L) {
  const char* name = lua_tostring(L, lua_upvalueindex(1));
  const char* src = lua_tostring(L, lua_upvalueindex(2));
  const int line = static_cast<int>(lua_tointeger(L, lua_upvalueindex(3)));
  char msg[400];
  if (lua_type(L, 1) != LUA_TTABLE) {
    std::snprintf(msg, sizeof msg, "param '%s' needs a table: param \"%s\" { default = ... }", name,
                  name);
    raise(L, msg);
  }
  lua_settop(L, 1);
  // unknown keys, with a suggestion (the schema lists the keys, as for every declaration)
  lua_pushnil(L);
  while (lua_next(L, 1) != 0) {
    lua_pop(L, 1);
    const char* key = lua_type(L, -1) == LUA_TSTRING ? lua_tostring(L, -1) : nullptr;
    bool known = false;
    const DeclSpec* spec = find_spec("param");
    if (key && spec)
      for (const KeySpec& k : spec->keys) known = known || std::strcmp(k.name, key) == 0;
    if (!known) {
      std::snprintf(msg, sizeof msg,
                    "param '%s': unknown key '%s' (keys: default, choices, min, max, description)",
                    name, key ? key : "(not a string)");
      raise(L, msg);
    }
  }
  lua_getfield(L, 1, "default");  // 2
  const int def_type = lua_type(L, 2);
  if (def_type != LUA_TSTRING && def_type != LUA_TNUMBER && def_type != LUA_TBOOLEAN) {
    std::snprintf(msg, sizeof msg, "param '%s': 'default' must be a string, a number or a boolean",
                  name);
    raise(L, msg);
  }
  if (def_type == LUA_TNUMBER && !std::isfinite(lua_tonumber(L, 2))) {
    std::snprintf(msg, sizeof msg, "param '%s': 'default' must be finite", name);
    raise(L, msg);
  }
  if (def_type == LUA_TSTRING && lua_rawlen(L, 2) > kMaxValueBytes) {
    std::snprintf(msg, sizeof msg, "param '%s': 'default' is longer than %zu bytes", name,
                  kMaxValueBytes);
    raise(L, msg);
  }
  lua_getfield(L, 1, "choices");  // 3
  int n_choices = 0;
  if (!lua_isnil(L, 3)) {
    n_choices = lua_istable(L, 3) ? static_cast<int>(lua_rawlen(L, 3)) : -1;
    if (def_type != LUA_TSTRING || n_choices < 1 || n_choices > kMaxChoices) {
      std::snprintf(
          msg, sizeof msg,
          "param '%s': 'choices' must be a list of 1 to %d strings, with a string default", name,
          kMaxChoices);
      raise(L, msg);
    }
    for (int i = 1; i <= n_choices; ++i) {
      if (lua_rawgeti(L, 3, i) != LUA_TSTRING || lua_rawlen(L, -1) > kMaxValueBytes) {
        std::snprintf(msg, sizeof msg,
                      "param '%s': choices[%d] must be a string of at most %zu bytes", name, i,
                      kMaxValueBytes);
        raise(L, msg);
      }
      lua_pop(L, 1);
    }
  }
  double lo = -HUGE_VAL, hi = HUGE_VAL;
  for (const char* bound : {"min", "max"}) {
    lua_getfield(L, 1, bound);
    if (!lua_isnil(L, -1)) {
      if (def_type != LUA_TNUMBER || lua_type(L, -1) != LUA_TNUMBER ||
          !std::isfinite(lua_tonumber(L, -1))) {
        std::snprintf(msg, sizeof msg,
                      "param '%s': '%s' must be a finite number, with a number default", name,
                      bound);
        raise(L, msg);
      }
      (bound[1] == 'i' ? lo : hi) = lua_tonumber(L, -1);
    }
    lua_pop(L, 1);
  }
  if (lo > hi) {
    std::snprintf(msg, sizeof msg, "param '%s': min %g is above max %g", name, lo, hi);
    raise(L, msg);
  }
  lua_getfield(L, 1, "description");  // 4
  if (!lua_isnil(L, 4) && lua_type(L, 4) != LUA_TSTRING) {
    std::snprintf(msg, sizeof msg, "param '%s': 'description' must be a string", name);
    raise(L, msg);
  }

  // the value: given by the host, else the default
  lua_getfield(L, LUA_REGISTRYINDEX, kGivenKey);  // 5
  lua_getfield(L, 5, name);                       // 6
  const bool given = lua_type(L, 6) == LUA_TSTRING;
  if (given) {
    if (!push_converted(L, 2, lua_tostring(L, 6))) {  // 7
      std::snprintf(msg, sizeof msg, "param '%s': the value '%.64s' is not a %s", name,
                    lua_tostring(L, 6),
                    def_type == LUA_TNUMBER ? "finite number" : "boolean (true or false)");
      raise(L, msg);
    }
  } else {
    lua_pushvalue(L, 2);  // 7
  }
  // the value (and so the default too) must satisfy the declaration
  if (n_choices > 0) {
    bool found = false;
    for (int i = 1; i <= n_choices && !found; ++i) {
      lua_rawgeti(L, 3, i);
      found = lua_rawequal(L, -1, 7) != 0;
      lua_pop(L, 1);
    }
    if (!found) {
      // "indirect, direct, femoral" into a fixed buffer
      char list[240] = {};
      std::size_t used = 0;
      for (int i = 1; i <= n_choices; ++i) {
        lua_rawgeti(L, 3, i);
        used += static_cast<std::size_t>(std::snprintf(
            list + std::min(used, sizeof list - 1), sizeof list - std::min(used, sizeof list - 1),
            "%s%s", i > 1 ? ", " : "", lua_tostring(L, -1)));
        lua_pop(L, 1);
      }
      std::snprintf(msg, sizeof msg, "param '%s': '%.64s' is not one of its choices (%s)%s", name,
                    lua_tostring(L, 7), list, given ? "" : " (the default)");
      raise(L, msg);
    }
  }
  if (def_type == LUA_TNUMBER && (lua_tonumber(L, 7) < lo || lua_tonumber(L, 7) > hi)) {
    std::snprintf(msg, sizeof msg, "param '%s': %g is outside [%g, %g]%s", name, lua_tonumber(L, 7),
                  lo, hi, given ? "" : " (the default)");
    raise(L, msg);
  }

  // record the declaration: { name, type, value, default, choices, min, max, description, given,
  // file, line }
  lua_getfield(L, LUA_REGISTRYINDEX, kDeclaredKey);  // 8
  const lua_Integer count = static_cast<lua_Integer>(lua_rawlen(L, 8));
  for (lua_Integer i = 1; i <= count; ++i) {
    lua_rawgeti(L, 8, i);
    lua_getfield(L, -1, "name");
    const bool twice = std::strcmp(lua_tostring(L, -1), name) == 0;
    lua_pop(L, 2);
    if (twice) {
      std::snprintf(msg, sizeof msg, "param '%s' is declared twice", name);
      raise(L, msg);
    }
  }
  if (count >= kMaxParams) {
    std::snprintf(msg, sizeof msg, "more than %d params", kMaxParams);
    raise(L, msg);
  }
  lua_createtable(L, 0, 11);
  lua_pushstring(L, name);
  lua_setfield(L, -2, "name");
  lua_pushstring(L, lua_typename(L, def_type));
  lua_setfield(L, -2, "type");
  lua_pushvalue(L, 7);
  lua_setfield(L, -2, "value");
  lua_pushvalue(L, 2);
  lua_setfield(L, -2, "default");
  lua_pushvalue(L, 3);
  lua_setfield(L, -2, "choices");
  lua_pushnumber(L, lo);
  lua_setfield(L, -2, "min");
  lua_pushnumber(L, hi);
  lua_setfield(L, -2, "max");
  lua_pushvalue(L, 4);
  lua_setfield(L, -2, "description");
  lua_pushboolean(L, given);
  lua_setfield(L, -2, "given");
  lua_pushstring(L, src);
  lua_setfield(L, -2, "file");
  lua_pushinteger(L, line);
  lua_setfield(L, -2, "line");
  lua_rawseti(L, 8, count + 1);
  lua_pushvalue(L, 7);
  return 1;
}

// param "name": the first call
int param_named(lua_State* L) {
  if (lua_type(L, 1) != LUA_TSTRING || lua_rawlen(L, 1) == 0 || lua_rawlen(L, 1) > kMaxNameBytes)
    return luaL_error(L, "param needs a name of 1 to %d bytes: param \"name\" { default = ... }",
                      static_cast<int>(kMaxNameBytes));
  const char* src = nullptr;
  int line = 0;
  caller_location(L, &src, &line);
  lua_pushvalue(L, 1);
  lua_pushstring(L, src);
  lua_pushinteger(L, line);
  lua_pushcclosure(L, param_body, 3);
  return 1;
}

std::string value_text(lua_State* L, int index) {
  switch (lua_type(L, index)) {
    case LUA_TBOOLEAN:
      return lua_toboolean(L, index) ? "true" : "false";
    case LUA_TNUMBER: {
      char buf[40];
      std::snprintf(buf, sizeof buf, "%.17g", lua_tonumber(L, index));
      return buf;
    }
    case LUA_TSTRING:
      return lua_tostring(L, index);
    default:
      return "";
  }
}

}  // namespace

void bind_params(lua_State* L, const std::map<std::string, std::string>& given) {
  lua_createtable(L, 0, static_cast<int>(given.size()));
  for (const auto& [k, v] : given) {
    lua_pushlstring(L, v.data(), v.size());
    lua_setfield(L, -2, k.c_str());
  }
  lua_setfield(L, LUA_REGISTRYINDEX, kGivenKey);
  lua_newtable(L);
  lua_setfield(L, LUA_REGISTRYINDEX, kDeclaredKey);
  lua_pushcfunction(L, param_named);
  lua_setglobal(L, "param");
}

std::vector<ScenarioParam> declared_params(lua_State* L) {
  std::vector<ScenarioParam> out;
  lua_getfield(L, LUA_REGISTRYINDEX, kDeclaredKey);
  const int list = lua_gettop(L);
  const lua_Integer n = lua_istable(L, list) ? static_cast<lua_Integer>(lua_rawlen(L, list)) : 0;
  for (lua_Integer i = 1; i <= n; ++i) {
    lua_rawgeti(L, list, i);
    const int e = lua_gettop(L);
    ScenarioParam p;
    lua_getfield(L, e, "name");
    p.name = lua_tostring(L, -1);
    lua_getfield(L, e, "type");
    p.type = lua_tostring(L, -1);
    lua_getfield(L, e, "value");
    p.value = value_text(L, -1);
    lua_getfield(L, e, "default");
    p.default_value = value_text(L, -1);
    lua_getfield(L, e, "min");
    p.min = lua_tonumber(L, -1);
    lua_getfield(L, e, "max");
    p.max = lua_tonumber(L, -1);
    lua_getfield(L, e, "description");
    if (lua_type(L, -1) == LUA_TSTRING) p.description = lua_tostring(L, -1);
    lua_getfield(L, e, "given");
    p.given = lua_toboolean(L, -1) != 0;
    lua_getfield(L, e, "file");
    p.where.file = lua_tostring(L, -1);
    lua_getfield(L, e, "line");
    p.where.line = static_cast<int>(lua_tointeger(L, -1));
    lua_getfield(L, e, "choices");
    if (lua_istable(L, -1)) {
      const lua_Integer c = static_cast<lua_Integer>(lua_rawlen(L, -1));
      for (lua_Integer k = 1; k <= c; ++k) {
        lua_rawgeti(L, -1, k);
        p.choices.emplace_back(lua_tostring(L, -1));
        lua_pop(L, 1);
      }
    }
    lua_settop(L, list);
    out.push_back(std::move(p));
  }
  lua_settop(L, list - 1);
  return out;
}

void check_given_params(const std::map<std::string, std::string>& given,
                        const std::vector<ScenarioParam>& declared, const std::string& chunk_name,
                        std::vector<Problem>* problems) {
  std::vector<std::string> names;
  for (const ScenarioParam& p : declared) names.push_back(p.name);
  for (const auto& [k, v] : given) {
    bool found = false;
    for (const std::string& n : names) found = found || n == k;
    if (found) continue;
    std::string msg = "--param " + k + "=...: the scenario declares no parameter '" + k + "'";
    msg += names.empty() ? " (it declares none)" : "";
    problems->push_back({chunk_name, 0, with_suggestion(msg, k, names)});
  }
}

}  // namespace trocar::lua::detail

namespace trocar::lua {

std::string parse_param_assignment(const std::string& text, std::string* key, std::string* value) {
  using detail::kMaxNameBytes;
  using detail::kMaxValueBytes;
  const std::size_t eq = text.find('=');
  if (eq == std::string::npos || eq == 0) return "expected NAME=VALUE, got '" + text + "'";
  *key = text.substr(0, eq);
  *value = text.substr(eq + 1);
  if (key->size() > kMaxNameBytes)
    return "the name '" + key->substr(0, kMaxNameBytes) + "...' is too long";
  if (value->size() > kMaxValueBytes) return "the value of '" + *key + "' is longer than 64 bytes";
  for (char c : *key)
    if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '_'))
      return "the name '" + *key + "' may hold only letters, digits and '_'";
  for (char c : *value)
    if (static_cast<unsigned char>(c) < 0x20 || c == 0x7f)
      return "the value of '" + *key + "' holds a control character";
  return "";
}

}  // namespace trocar::lua
