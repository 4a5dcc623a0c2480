// Sandbox implementation: allocator limit, instruction budget, the safe library set and the
// wrappers (load, pcall, xpcall, setmetatable, collectgarbage, require, trocar.time).
//
// Lua is C and reports errors with longjmp, so no function in this file that can raise a Lua error
// holds a C++ object with a destructor at that point: messages are built with lua_pushfstring.
#include "trocar/lua/sandbox.h"

#include <cstdio>
#include <cstdlib>
#include <cstring>

#include <lua.hpp>

namespace trocar::lua {

// per-state bookkeeping, reachable from the allocator's user pointer
struct Sandbox::Alloc {
  Sandbox* owner = nullptr;
  std::size_t used = 0;
  std::size_t peak = 0;
  std::size_t limit = 0;
  bool unlimited = false;
  bool memory_exceeded = false;  // set by the allocator, cleared on every entry
  std::int64_t budget = 0;       // instructions per entry
  std::int64_t executed = 0;     // instructions of the current entry (in hook steps)
  bool budget_exceeded = false;  // once set, pcall cannot swallow the error
  double time = 0.0;             // s, for trocar.time()
  std::string library_dir;
  std::string where;             // chunk being run, for memory-limit messages
};

namespace {

constexpr int kHookInterval = 1000;  // instructions between count-hook calls

void* limited_alloc(void* ud, void* ptr, std::size_t osize, std::size_t nsize) {
  auto* a = static_cast<Sandbox::Alloc*>(ud);
  // when ptr is null, osize encodes the object type, not a size
  const std::size_t old = ptr ? osize : 0;
  if (nsize == 0) {
    a->used -= old;
    std::free(ptr);
    return nullptr;
  }
  if (!a->unlimited && nsize > old && a->used - old + nsize > a->limit) {
    a->memory_exceeded = true;
    return nullptr;
  }
  void* p = std::realloc(ptr, nsize);
  if (!p) return nullptr;
  a->used = a->used - old + nsize;
  if (a->used > a->peak) a->peak = a->used;
  return p;
}

Sandbox::Alloc* runtime(lua_State* L) {
  void* ud = nullptr;
  lua_getallocf(L, &ud);
  return static_cast<Sandbox::Alloc*>(ud);
}

void budget_hook(lua_State* L, lua_Debug* ar) {
  (void)ar;
  Sandbox::Alloc* a = runtime(L);
  a->executed += kHookInterval;
  if (a->executed <= a->budget && !a->budget_exceeded) return;
  a->budget_exceeded = true;
  lua_Debug here;
  if (lua_getstack(L, 0, &here) && lua_getinfo(L, "Sl", &here) && here.currentline > 0) {
    lua_pushfstring(L, "%s:%d: instruction budget of %I instructions exceeded (runaway loop?)",
                    here.short_src, here.currentline, static_cast<lua_Integer>(a->budget));
  } else {
    lua_pushfstring(L, "instruction budget of %I instructions exceeded (runaway loop?)",
                    static_cast<lua_Integer>(a->budget));
  }
  lua_error(L);
}

// message handler: turn non-string errors into strings (no traceback: authors read file:line)
int message_handler(lua_State* L) {
  if (lua_type(L, 1) == LUA_TSTRING) return 1;
  if (luaL_callmeta(L, 1, "__tostring") && lua_type(L, -1) == LUA_TSTRING) return 1;
  lua_pushfstring(L, "(error object is a %s value)", luaL_typename(L, 1));
  return 1;
}

// load(chunk [, chunkname [, mode [, env]]]): strings only, text mode only
int sb_load(lua_State* L) {
  std::size_t len = 0;
  const char* s = lua_tolstring(L, 1, &len);
  if (!s || lua_type(L, 1) != LUA_TSTRING) {
    luaL_pushfail(L);
    lua_pushliteral(L, "load: only string chunks are allowed in scenarios");
    return 2;
  }
  const char* name = luaL_optstring(L, 2, "=(load)");
  const char* mode = luaL_optstring(L, 3, "t");
  if (std::strchr(mode, 'b')) {
    luaL_pushfail(L);
    lua_pushliteral(L, "load: binary chunks are not allowed in scenarios");
    return 2;
  }
  const bool has_env = !lua_isnone(L, 4);
  int status = luaL_loadbufferx(L, s, len, name, "t");
  if (status != LUA_OK) {
    luaL_pushfail(L);
    lua_insert(L, -2);
    return 2;
  }
  if (has_env) {
    lua_pushvalue(L, 4);
    if (!lua_setupvalue(L, -2, 1)) lua_pop(L, 1);
  }
  return 1;
}

// pcall/xpcall that cannot swallow a budget or memory stop
int finish_pcall(lua_State* L, int status, int base) {
  Sandbox::Alloc* a = runtime(L);
  if (status != LUA_OK && (a->budget_exceeded || a->memory_exceeded)) return lua_error(L);
  if (status != LUA_OK) {
    lua_pushboolean(L, 0);
    lua_insert(L, -2);
    return 2;
  }
  lua_pushboolean(L, 1);
  lua_insert(L, base);
  return lua_gettop(L) - base + 1;
}

int sb_pcall(lua_State* L) {
  luaL_checkany(L, 1);
  const int base = 1;
  int status = lua_pcall(L, lua_gettop(L) - 1, LUA_MULTRET, 0);
  return finish_pcall(L, status, base);
}

int sb_xpcall(lua_State* L) {
  const int n = lua_gettop(L);
  luaL_checktype(L, 2, LUA_TFUNCTION);
  lua_pushvalue(L, 1);  // function
  lua_copy(L, 2, 1);    // handler at 1
  lua_replace(L, 2);    // function at 2
  int status = lua_pcall(L, n - 2, LUA_MULTRET, 1);
  return finish_pcall(L, status, 2);
}

int sb_setmetatable(lua_State* L) {
  luaL_checktype(L, 1, LUA_TTABLE);
  const int t = lua_type(L, 2);
  luaL_argexpected(L, t == LUA_TNIL || t == LUA_TTABLE, 2, "nil or table");
  if (t == LUA_TTABLE) {
    lua_getfield(L, 2, "__gc");
    const bool gc = !lua_isnil(L, -1);
    lua_pop(L, 1);
    if (gc) return luaL_error(L, "__gc metamethods are not allowed in scenarios");
  }
  if (luaL_getmetafield(L, 1, "__metatable") != LUA_TNIL)
    return luaL_error(L, "cannot change a protected metatable");
  lua_settop(L, 2);
  lua_setmetatable(L, 1);
  return 1;
}

int sb_collectgarbage(lua_State* L) {
  const char* opt = luaL_optstring(L, 1, "collect");
  if (std::strcmp(opt, "count") == 0) {
    const int k = lua_gc(L, LUA_GCCOUNT, 0);
    const int b = lua_gc(L, LUA_GCCOUNTB, 0);
    lua_pushnumber(L, static_cast<lua_Number>(k) + static_cast<lua_Number>(b) / 1024.0);
    return 1;
  }
  if (std::strcmp(opt, "collect") == 0) {
    lua_gc(L, LUA_GCCOLLECT);
    lua_pushinteger(L, 0);
    return 1;
  }
  if (std::strcmp(opt, "step") == 0) {
    lua_pushboolean(L, lua_gc(L, LUA_GCSTEP, 0));
    return 1;
  }
  return luaL_error(L, "collectgarbage('%s') is not allowed in scenarios (only count, collect, step)",
                    opt);
}

int sb_time(lua_State* L) {
  lua_pushnumber(L, runtime(L)->time);
  return 1;
}

bool valid_module_name(const char* s) {
  if (!*s || *s == '.') return false;
  char prev = 0;
  for (const char* p = s; *p; ++p) {
    const char c = *p;
    const bool ok = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') ||
                    c == '_' || c == '-' || c == '.';
    if (!ok || (c == '.' && prev == '.')) return false;
    prev = c;
  }
  return prev != '.';
}

// require(name): only <library_dir>/<name with dots as slashes>.lua, text chunks, cached
int sb_require(lua_State* L) {
  const char* name = luaL_checkstring(L, 1);
  Sandbox::Alloc* a = runtime(L);
  if (a->library_dir.empty()) return luaL_error(L, "require is not available here");
  if (!valid_module_name(name))
    return luaL_error(L, "require '%s': module names may only use letters, digits, '_', '-' and "
                         "'.' (modules live in the scenario library folder)", name);
  lua_getfield(L, LUA_REGISTRYINDEX, "trocar.modules");
  lua_getfield(L, -1, name);
  if (lua_toboolean(L, -1)) {
    if (lua_type(L, -1) == LUA_TLIGHTUSERDATA)
      return luaL_error(L, "require '%s': circular require", name);
    return 1;
  }
  lua_pop(L, 1);
  const int cache = lua_gettop(L);

  // path: library_dir/name.lua with dots as folder separators
  lua_pushstring(L, name);
  luaL_gsub(L, name, ".", "/");
  const char* rel = lua_tostring(L, -1);
  const char* path = lua_pushfstring(L, "%s/%s.lua", a->library_dir.c_str(), rel);
  FILE* f = std::fopen(path, "rb");
  if (!f)
    return luaL_error(L, "module '%s' not found in the scenario library (%s)", name, path);
  std::fseek(f, 0, SEEK_END);
  const long size = std::ftell(f);
  std::fclose(f);
  if (size < 0) return luaL_error(L, "module '%s': cannot read %s", name, path);
  char* buf = static_cast<char*>(lua_newuserdatauv(L, static_cast<std::size_t>(size) + 1, 0));
  f = std::fopen(path, "rb");
  if (!f) return luaL_error(L, "module '%s': cannot read %s", name, path);
  const std::size_t got = std::fread(buf, 1, static_cast<std::size_t>(size), f);
  std::fclose(f);
  const char* chunkname = lua_pushfstring(L, "@%s", path);
  if (luaL_loadbufferx(L, buf, got, chunkname, "t") != LUA_OK) return lua_error(L);

  // mark as loading, run, cache the result (true if it returned nothing)
  lua_pushlightuserdata(L, a);
  lua_setfield(L, cache, name);
  lua_pushstring(L, name);
  lua_call(L, 1, 1);
  if (lua_isnil(L, -1)) {
    lua_pop(L, 1);
    lua_pushboolean(L, 1);
  }
  lua_pushvalue(L, -1);
  lua_setfield(L, cache, name);
  return 1;
}

void open_safe_libraries(lua_State* L) {
  luaL_requiref(L, LUA_GNAME, luaopen_base, 1);
  lua_pop(L, 1);
  luaL_requiref(L, LUA_STRLIBNAME, luaopen_string, 1);
  // string.dump makes binary chunks; scripts do not need it
  lua_pushnil(L);
  lua_setfield(L, -2, "dump");
  lua_pop(L, 1);
  luaL_requiref(L, LUA_TABLIBNAME, luaopen_table, 1);
  lua_pop(L, 1);
  luaL_requiref(L, LUA_MATHLIBNAME, luaopen_math, 1);
  lua_pop(L, 1);
  luaL_requiref(L, LUA_UTF8LIBNAME, luaopen_utf8, 1);
  lua_pop(L, 1);

  lua_pushglobaltable(L);
  for (const char* unsafe : {"dofile", "loadfile", "load", "collectgarbage", "pcall", "xpcall",
                             "setmetatable", "require", "warn"}) {
    lua_pushnil(L);
    lua_setfield(L, -2, unsafe);
  }
  const luaL_Reg wrappers[] = {{"load", sb_load},
                               {"pcall", sb_pcall},
                               {"xpcall", sb_xpcall},
                               {"setmetatable", sb_setmetatable},
                               {"collectgarbage", sb_collectgarbage},
                               {"require", sb_require},
                               {nullptr, nullptr}};
  luaL_setfuncs(L, wrappers, 0);
  lua_newtable(L);
  lua_pushcfunction(L, sb_time);
  lua_setfield(L, -2, "time");
  lua_setfield(L, -2, "trocar");
  lua_pop(L, 1);

  lua_newtable(L);
  lua_setfield(L, LUA_REGISTRYINDEX, "trocar.modules");
}

}  // namespace

Sandbox* sandbox_of(lua_State* L) {
  void* ud = nullptr;
  if (lua_getallocf(L, &ud) != limited_alloc) return nullptr;
  return static_cast<Sandbox::Alloc*>(ud)->owner;
}

Sandbox::Sandbox(SandboxLimits limits, std::string library_dir)
    : limits_(limits), library_dir_(std::move(library_dir)), alloc_(std::make_unique<Alloc>()) {
  alloc_->owner = this;
  alloc_->limit = limits_.memory_bytes;
  alloc_->budget = limits_.instruction_budget;
  alloc_->library_dir = library_dir_;
  alloc_->unlimited = true;  // the libraries themselves always fit
  L_ = lua_newstate(limited_alloc, alloc_.get());
  if (L_) {
    open_safe_libraries(L_);
    lua_sethook(L_, budget_hook, LUA_MASKCOUNT, kHookInterval);
  }
  alloc_->unlimited = false;
}

Sandbox::~Sandbox() {
  if (L_) {
    alloc_->unlimited = true;
    lua_close(L_);
  }
}

std::size_t Sandbox::memory_used() const { return alloc_->used; }
std::size_t Sandbox::memory_peak() const { return alloc_->peak; }
void Sandbox::set_unlimited_memory(bool unlimited) { alloc_->unlimited = unlimited; }
void Sandbox::set_time(double seconds) { alloc_->time = seconds; }

namespace {

std::string pop_message(lua_State* L, int status, const Sandbox::Alloc& a, const char* where) {
  std::string msg;
  if (status == LUA_ERRMEM || a.memory_exceeded) {
    char buf[160];
    std::snprintf(buf, sizeof buf, "%s: memory limit of %zu MiB exceeded (memory bomb?)", where,
                  a.limit >> 20);
    msg = buf;
  } else {
    const char* s = lua_tostring(L, -1);
    msg = s ? s : "(error without message)";
  }
  lua_pop(L, 1);
  return msg;
}

}  // namespace

Result<void> Sandbox::finish_load(int status, int nresults) {
  if (status != LUA_OK) {
    // load errors already carry "file:line:"
    std::string m = pop_message(L_, status, *alloc_, "load");
    return make_error("", m);
  }
  return call(0, nresults);
}

Result<void> Sandbox::run_file(const std::string& path, int nresults, const std::string& display) {
  if (!L_) return make_error(path, "could not create a Lua state");
  FILE* f = std::fopen(path.c_str(), "rb");
  if (!f) return make_error(display.empty() ? path : display, "cannot open file");
  std::string code;
  char buf[4096];
  std::size_t n = 0;
  while ((n = std::fread(buf, 1, sizeof buf, f)) > 0) code.append(buf, n);
  std::fclose(f);
  return run_string(code, display.empty() ? path : display, nresults);
}

Result<void> Sandbox::run_string(const std::string& code, const std::string& chunk_name,
                                 int nresults) {
  if (!L_) return make_error(chunk_name, "could not create a Lua state");
  alloc_->memory_exceeded = false;
  const std::string name = "@" + chunk_name;
  const int status = luaL_loadbufferx(L_, code.data(), code.size(), name.c_str(), "t");
  alloc_->where = chunk_name;
  Result<void> r = finish_load(status, nresults);
  alloc_->where.clear();
  return r;
}

Result<void> Sandbox::call(int nargs, int nresults, const std::string& context) {
  // fresh budget for this entry
  alloc_->executed = 0;
  alloc_->budget_exceeded = false;
  alloc_->memory_exceeded = false;
  const int fn = lua_gettop(L_) - nargs;
  lua_pushcfunction(L_, message_handler);
  lua_insert(L_, fn);
  const int status = lua_pcall(L_, nargs, nresults, fn);
  if (status == LUA_OK) {
    lua_remove(L_, fn);
    return {};
  }
  std::string m =
      pop_message(L_, status, *alloc_, alloc_->where.empty() ? "script" : alloc_->where.c_str());
  lua_remove(L_, fn);
  alloc_->budget_exceeded = false;
  alloc_->memory_exceeded = false;
  lua_gc(L_, LUA_GCCOLLECT);
  if (!context.empty()) m += " (" + context + ")";
  return make_error("", m);
}

Result<void> Sandbox::call_global(const std::string& name, const std::string& context) {
  if (lua_getglobal(L_, name.c_str()) != LUA_TFUNCTION) {
    lua_pop(L_, 1);
    return make_error("", "no global function '" + name + "'");
  }
  return call(0, 0, context);
}

}  // namespace trocar::lua
