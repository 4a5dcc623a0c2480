// Sandbox implementation: allocator limit, instruction budget, the safe library set and the
// wrappers (load, pcall, xpcall, setmetatable, collectgarbage, require, trocar.time).
//
// Lua is C and reports errors with longjmp, so no function in this file that can raise a Lua error
// holds a C++ object with a destructor at that point: messages are built with lua_pushfstring.
#include "trocar/lua/sandbox.h"

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <new>

#include <sys/stat.h>

#include <lua.hpp>

#include "trocar/input_file.h"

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
  bool budget_exceeded = false;  // once set, pcall cannot swallow the error and no message
                                 // handler runs script code (handlers run with hooks off)
  const char* stop_reason = "";  // what exceeded: instruction budget, callback or session time
  // wall-clock limits: per entry into Lua and summed over the state's life (the session)
  double entry_limit_s = 0.0;
  double total_limit_s = 0.0;
  double total_used_s = 0.0;     // s of completed entries
  std::chrono::steady_clock::time_point entry_start{};
  bool in_entry = false;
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

double entry_seconds(const Sandbox::Alloc& a) {
  if (!a.in_entry) return 0.0;
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - a.entry_start).count();
}

// true (with a->stop_reason set) once this entry must stop
bool over_limits(Sandbox::Alloc* a) {
  if (a->budget_exceeded) return true;
  if (a->executed > a->budget) {
    a->stop_reason = "instruction budget";
  } else {
    const double t = entry_seconds(*a);
    if (a->entry_limit_s > 0 && t > a->entry_limit_s)
      a->stop_reason = "time limit per callback";
    else if (a->total_limit_s > 0 && a->total_used_s + t > a->total_limit_s)
      a->stop_reason = "time limit per session";
    else
      return false;
  }
  a->budget_exceeded = true;
  return true;
}

// Raises the stop error. The hook runs with hooks off, and so does any message handler the error
// reaches from here: sb_xpcall's handler wrapper and message_handler therefore never run script
// code once budget_exceeded is set (otherwise a handler could loop forever unobserved).
int raise_stop(lua_State* L, Sandbox::Alloc* a) {
  const bool budget = std::strcmp(a->stop_reason, "instruction budget") == 0;
  lua_Debug here;
  if (lua_getstack(L, 0, &here) && lua_getinfo(L, "Sl", &here) && here.currentline > 0) {
    if (budget)
      lua_pushfstring(L, "%s:%d: instruction budget of %I instructions exceeded (runaway loop?)",
                      here.short_src, here.currentline, static_cast<lua_Integer>(a->budget));
    else
      lua_pushfstring(L, "%s:%d: %s of %f s exceeded (runaway script?)", here.short_src,
                      here.currentline, a->stop_reason,
                      std::strcmp(a->stop_reason, "time limit per callback") == 0 ? a->entry_limit_s
                                                                                   : a->total_limit_s);
  } else if (budget) {
    lua_pushfstring(L, "instruction budget of %I instructions exceeded (runaway loop?)",
                    static_cast<lua_Integer>(a->budget));
  } else {
    lua_pushfstring(L, "%s exceeded (runaway script?)", a->stop_reason);
  }
  return lua_error(L);
}

void budget_hook(lua_State* L, lua_Debug* ar) {
  (void)ar;
  Sandbox::Alloc* a = runtime(L);
  a->executed += kHookInterval;
  if (!over_limits(a)) return;
  raise_stop(L, a);
}

// message handler: turn non-string errors into strings (no traceback: authors read file:line)
int message_handler(lua_State* L) {
  if (lua_type(L, 1) == LUA_TSTRING) return 1;
  // a __tostring is script code: not after a stop (hooks may be off here)
  if (!runtime(L)->budget_exceeded && luaL_callmeta(L, 1, "__tostring") &&
      lua_type(L, -1) == LUA_TSTRING)
    return 1;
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

// xpcall's message handler around the script's: after a budget or memory stop the error passes
// through untouched (the script's handler would run with hooks off, beyond any budget); otherwise
// the script's handler runs as usual, under the budget.
int guarded_handler(lua_State* L) {
  Sandbox::Alloc* a = runtime(L);
  if (a->budget_exceeded || a->memory_exceeded) return 1;  // the error object as it is
  lua_pushvalue(L, lua_upvalueindex(1));
  lua_insert(L, 1);
  lua_call(L, lua_gettop(L) - 1, 1);
  return 1;
}

int sb_xpcall(lua_State* L) {
  const int n = lua_gettop(L);
  luaL_checktype(L, 2, LUA_TFUNCTION);
  lua_pushvalue(L, 2);
  lua_pushcclosure(L, guarded_handler, 1);
  lua_replace(L, 2);    // wrapped handler at 2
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
  // a regular file within the script size cap (no C++ objects alive across the Lua errors below)
  struct stat st {};
  if (::stat(path, &st) != 0)
    return luaL_error(L, "module '%s' not found in the scenario library (%s)", name, path);
  if (!S_ISREG(st.st_mode))
    return luaL_error(L, "module '%s': %s is not a regular file", name, path);
  if (st.st_size < 0 || static_cast<unsigned long long>(st.st_size) > kMaxScriptBytes)
    return luaL_error(L, "module '%s': %s is larger than the %d MiB limit for Lua files", name, path,
                      static_cast<int>(kMaxScriptBytes >> 20));
  const std::size_t size = static_cast<std::size_t>(st.st_size);
  char* buf = static_cast<char*>(lua_newuserdatauv(L, size + 1, 0));
  FILE* f = std::fopen(path, "rb");
  if (!f) return luaL_error(L, "module '%s': cannot read %s", name, path);
  const std::size_t got = std::fread(buf, 1, size, f);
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

// ---- the string library: C work charged to the budget, pattern cost bounded ----

constexpr double kMaxPatternWork = 1e9;  // estimated backtracking steps a pattern call may take

// backtracking quantifiers (* + - ?) outside %-escapes and [sets]
int pattern_quantifiers(const char* p, std::size_t n) {
  int q = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const char c = p[i];
    if (c == '%') {
      ++i;
      continue;
    }
    if (c == '[') {
      ++i;
      if (i < n && p[i] == '^') ++i;
      if (i < n && p[i] == ']') ++i;
      while (i < n && p[i] != ']') {
        if (p[i] == '%') ++i;
        ++i;
      }
      continue;
    }
    if ((c == '*' || c == '+' || c == '-' || c == '?') && i > 0) ++q;
  }
  return q;
}

// string.find / match / gmatch / gsub: upvalue 1 the library function; charges the subject length
// and refuses a pattern whose worst-case backtracking on this subject is out of reach
int sb_string_pattern(lua_State* L) {
  std::size_t ls = 0, lp = 0;
  const char* subject = luaL_checklstring(L, 1, &ls);
  (void)subject;
  const char* pattern = luaL_checklstring(L, 2, &lp);
  const bool plain = lua_toboolean(L, lua_upvalueindex(2)) && lua_toboolean(L, 4);
  charge_instructions(L, static_cast<std::int64_t>((ls + lp) / 4));
  if (!plain) {
    const int q = pattern_quantifiers(pattern, lp);
    double work = 1.0;
    for (int i = 0; i < q && work <= kMaxPatternWork; ++i) work *= static_cast<double>(ls) + 1.0;
    if (q > 1 && work > kMaxPatternWork)
      return luaL_error(L, "pattern with %d repetition items is too costly for a %I-byte subject "
                           "(match smaller pieces)", q, static_cast<lua_Integer>(ls));
  }
  lua_pushvalue(L, lua_upvalueindex(1));
  lua_insert(L, 1);
  lua_call(L, lua_gettop(L) - 1, LUA_MULTRET);
  return lua_gettop(L);
}

// string.rep: the result's length charged before it is built
int sb_string_rep(lua_State* L) {
  std::size_t l = 0, lsep = 0;
  luaL_checklstring(L, 1, &l);
  const lua_Integer n = luaL_checkinteger(L, 2);
  luaL_optlstring(L, 3, "", &lsep);
  // the allocator bounds the result; its C work is charged once it is built
  lua_pushvalue(L, lua_upvalueindex(1));
  lua_insert(L, 1);
  lua_call(L, lua_gettop(L) - 1, 1);
  if (n > 0) {
    const double total = (static_cast<double>(l) + static_cast<double>(lsep)) * static_cast<double>(n);
    charge_instructions(L, total > 1e15 ? static_cast<std::int64_t>(1e15) : static_cast<std::int64_t>(total / 16));
  }
  return 1;
}

int sb_readonly(lua_State* L) {
  return luaL_error(L, "the string library is read-only in scenarios");
}

void protect_string_library(lua_State* L) {
  lua_getglobal(L, "string");
  const int lib = lua_gettop(L);
  for (const char* fn : {"find", "match", "gmatch", "gsub"}) {
    lua_getfield(L, lib, fn);
    lua_pushboolean(L, std::strcmp(fn, "find") == 0);  // find has a `plain` argument
    lua_pushcclosure(L, sb_string_pattern, 2);
    lua_setfield(L, lib, fn);
  }
  lua_getfield(L, lib, "rep");
  lua_pushcclosure(L, sb_string_rep, 1);
  lua_setfield(L, lib, "rep");
  // the string metatable: hidden from getmetatable, so a scenario cannot replace __index
  lua_pushliteral(L, "");
  if (lua_getmetatable(L, -1)) {
    lua_pushboolean(L, 0);
    lua_setfield(L, -2, "__metatable");
    lua_pop(L, 1);
  }
  lua_pop(L, 1);
  // the global `string`: a read-only view of the library
  lua_newtable(L);
  lua_newtable(L);
  lua_pushvalue(L, lib);
  lua_setfield(L, -2, "__index");
  lua_pushcfunction(L, sb_readonly);
  lua_setfield(L, -2, "__newindex");
  lua_pushboolean(L, 0);
  lua_setfield(L, -2, "__metatable");
  lua_setmetatable(L, -2);
  lua_setglobal(L, "string");
  lua_pop(L, 1);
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
  protect_string_library(L);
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
  alloc_->entry_limit_s = limits_.callback_seconds;
  alloc_->total_limit_s = limits_.session_seconds;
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
double Sandbox::script_seconds() const { return alloc_->total_used_s; }

void charge_instructions(lua_State* L, std::int64_t n) {
  void* ud = nullptr;
  if (lua_getallocf(L, &ud) != limited_alloc || n <= 0) return;
  auto* a = static_cast<Sandbox::Alloc*>(ud);
  a->executed = n > a->budget ? a->budget + 1 : a->executed + n;
  if (over_limits(a)) raise_stop(L, a);
}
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
  auto code = read_input_file(path, kMaxScriptBytes, "Lua file");
  if (!code.ok()) return make_error(display.empty() ? path : display, code.error().message());
  return run_string(code.value(), display.empty() ? path : display, nresults);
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
  // fresh budget and clock for this entry (a nested entry shares its caller's)
  const bool outer = !alloc_->in_entry;
  if (outer) {
    alloc_->executed = 0;
    alloc_->budget_exceeded = false;
    alloc_->memory_exceeded = false;
    alloc_->stop_reason = "";
    alloc_->in_entry = true;
    alloc_->entry_start = std::chrono::steady_clock::now();
  }
  const int fn = lua_gettop(L_) - nargs;
  lua_pushcfunction(L_, message_handler);
  lua_insert(L_, fn);
  const int status = lua_pcall(L_, nargs, nresults, fn);
  if (outer) {
    alloc_->total_used_s += entry_seconds(*alloc_);
    alloc_->in_entry = false;
  }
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
