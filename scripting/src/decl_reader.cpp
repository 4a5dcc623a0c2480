#include "decl_reader.h"

#include <cmath>
#include <cstdio>

namespace trocar::lua {

std::string fmt(double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%g", v);
  return buf;
}

int array_length(lua_State* L, int idx) { return static_cast<int>(lua_rawlen(L, idx)); }

bool read_vec3(lua_State* L, int idx, Vec3* out) {
  if (lua_type(L, idx) != LUA_TTABLE || array_length(L, idx) != 3) return false;
  idx = lua_absindex(L, idx);
  for (int i = 0; i < 3; ++i) {
    lua_rawgeti(L, idx, i + 1);
    const bool ok = lua_type(L, -1) == LUA_TNUMBER;
    const double v = ok ? lua_tonumber(L, -1) : 0.0;
    lua_pop(L, 1);
    if (!ok || !std::isfinite(v)) return false;
    (*out)[i] = v;
  }
  return true;
}

DeclReader::DeclReader(lua_State* L, int index, std::string what, const char* kind,
                       SourceLine where, std::vector<Problem>* problems)
    : L_(L), index_(lua_absindex(L, index)), what_(std::move(what)), where_(std::move(where)),
      problems_(problems) {
  const DeclSpec* spec = find_spec(kind);
  if (!spec) return;
  std::vector<std::string> names;
  for (const KeySpec& k : spec->keys) names.push_back(k.name);
  // unknown keys (string keys only; array items belong to list declarations)
  lua_pushnil(L_);
  while (lua_next(L_, index_) != 0) {
    lua_pop(L_, 1);
    if (lua_type(L_, -1) == LUA_TSTRING) {
      const std::string key = lua_tostring(L_, -1);
      bool known = false;
      for (const auto& n : names) known = known || n == key;
      if (!known) {
        const std::string s = suggest(key, names);
        problem("unknown key '" + key + "' in " + what_ +
                (s.empty() ? std::string() : "; did you mean '" + s + "'?"));
      }
    } else if (lua_type(L_, -1) == LUA_TNUMBER) {
      problem(what_ + " takes named keys only (key = value), not a list");
      lua_pop(L_, 1);
      break;
    }
  }
  for (const KeySpec& k : spec->keys)
    if (k.required && !has(k.name))
      problem(what_ + ": missing required key '" + k.name + "' (" + k.doc + ")");
}

void DeclReader::problem(const std::string& message) const {
  problems_->push_back(Problem{where_.file, where_.line, message});
}

bool DeclReader::push(const char* key) const {
  lua_pushstring(L_, key);
  lua_rawget(L_, index_);
  if (lua_isnil(L_, -1)) {
    lua_pop(L_, 1);
    return false;
  }
  return true;
}

bool DeclReader::has(const char* key) const {
  if (!push(key)) return false;
  lua_pop(L_, 1);
  return true;
}

int DeclReader::type(const char* key) const {
  if (!push(key)) return LUA_TNIL;
  const int t = lua_type(L_, -1);
  lua_pop(L_, 1);
  return t;
}

void DeclReader::wrong_type(const char* key, const char* expected) const {
  lua_pushstring(L_, key);
  lua_rawget(L_, index_);
  const char* got = lua_typename(L_, lua_type(L_, -1));
  lua_pop(L_, 1);
  problem(what_ + ": '" + key + "' must be " + expected + " (got " + got + ")");
}

double DeclReader::number(const char* key, double fallback) const {
  if (!push(key)) return fallback;
  const bool ok = lua_type(L_, -1) == LUA_TNUMBER;
  const double v = ok ? lua_tonumber(L_, -1) : fallback;
  lua_pop(L_, 1);
  if (!ok) {
    wrong_type(key, "a number");
    return fallback;
  }
  if (!std::isfinite(v)) {
    problem(what_ + ": '" + key + "' must be finite");
    return fallback;
  }
  return v;
}

double DeclReader::number_in(const char* key, double fallback, double lo, bool lo_open, double hi,
                             bool hi_open) const {
  if (!has(key)) return fallback;
  const double v = number(key, fallback);
  const bool lo_bad = lo_open ? !(v > lo) : !(v >= lo);
  const bool hi_bad = hi_open ? !(v < hi) : !(v <= hi);
  if (lo_bad || hi_bad) {
    std::string range;
    if (hi >= 1e300)
      range = std::string(lo_open ? "> " : ">= ") + fmt(lo);
    else
      range = "in " + std::string(lo_open ? "(" : "[") + fmt(lo) + ", " + fmt(hi) + (hi_open ? ")" : "]");
    problem(what_ + ": " + key + " = " + fmt(v) + " is out of range (must be " + range + ")");
    return fallback;
  }
  return v;
}

long DeclReader::integer(const char* key, long fallback, long lo, long hi) const {
  if (!push(key)) return fallback;
  const bool ok = lua_isinteger(L_, -1) ||
                  (lua_type(L_, -1) == LUA_TNUMBER &&
                   lua_tonumber(L_, -1) == std::floor(lua_tonumber(L_, -1)));
  const double v = ok ? lua_tonumber(L_, -1) : 0.0;
  lua_pop(L_, 1);
  if (!ok) {
    wrong_type(key, "an integer");
    return fallback;
  }
  if (v < static_cast<double>(lo) || v > static_cast<double>(hi)) {
    problem(what_ + ": " + key + " = " + fmt(v) + " is out of range (must be in [" +
            std::to_string(lo) + ", " + std::to_string(hi) + "])");
    return fallback;
  }
  return static_cast<long>(v);
}

double DeclReader::bounded(const char* key, double fallback, const Bound& b) const {
  if (!has(key)) return fallback;
  const double v = number(key, fallback);
  if (!b.admits(v)) {
    problem(what_ + ": " + out_of_range(b, key, v));
    return fallback;
  }
  return v;
}

long DeclReader::bounded_integer(const char* key, long fallback, const Bound& b) const {
  if (!has(key)) return fallback;
  // within long, so the bound reports the range (every integer bound is far inside it)
  const long v = integer(key, fallback, -(1L << 52), 1L << 52);
  if (!b.admits(static_cast<double>(v))) {
    problem(what_ + ": " + out_of_range(b, key, static_cast<double>(v)));
    return fallback;
  }
  return v;
}

Vec3 DeclReader::bounded_vec3(const char* key, const Vec3& fallback, const Bound& component) const {
  if (!has(key)) return fallback;
  const Vec3 v = vec3(key, fallback);
  static const char* const axis[3] = {".x", ".y", ".z"};
  for (int k = 0; k < 3; ++k)
    if (!component.admits(v[k])) {
      problem(what_ + ": " + out_of_range(component, std::string(key) + axis[k], v[k]));
      return fallback;
    }
  return v;
}

bool DeclReader::boolean(const char* key, bool fallback) const {
  if (!push(key)) return fallback;
  const bool ok = lua_type(L_, -1) == LUA_TBOOLEAN;
  const bool v = ok ? lua_toboolean(L_, -1) != 0 : fallback;
  lua_pop(L_, 1);
  if (!ok) wrong_type(key, "true or false");
  return v;
}

std::string DeclReader::string(const char* key, const std::string& fallback) const {
  if (!push(key)) return fallback;
  const bool ok = lua_type(L_, -1) == LUA_TSTRING;
  std::string v = ok ? std::string(lua_tostring(L_, -1)) : fallback;
  lua_pop(L_, 1);
  if (!ok) wrong_type(key, "a string");
  return v;
}

Vec3 DeclReader::vec3(const char* key, const Vec3& fallback) const {
  if (!push(key)) return fallback;
  Vec3 v;
  const bool ok = read_vec3(L_, -1, &v);
  lua_pop(L_, 1);
  if (!ok) {
    problem(what_ + ": '" + key + "' must be a point {x, y, z} of three finite numbers");
    return fallback;
  }
  return v;
}

LuaRef DeclReader::function(const char* key) const {
  if (!push(key)) return {};
  if (lua_type(L_, -1) != LUA_TFUNCTION) {
    lua_pop(L_, 1);
    wrong_type(key, "a function");
    return {};
  }
  return LuaRef{luaL_ref(L_, LUA_REGISTRYINDEX)};
}

int DeclReader::push_table(const char* key) const {
  if (!push(key)) return 0;
  if (lua_type(L_, -1) != LUA_TTABLE) {
    lua_pop(L_, 1);
    wrong_type(key, "a table");
    return 0;
  }
  return lua_gettop(L_);
}

}  // namespace trocar::lua
