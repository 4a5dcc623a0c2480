// DeclReader: reads one declaration table against its schema entry, collecting problems.
//
// All reads are raw (no metamethods) and happen while the sandbox's memory limit is lifted, so they
// cannot raise Lua errors; every problem is appended to a list with the declaration's file:line.
#pragma once

#include <string>
#include <vector>

#include <lua.hpp>

#include "trocar/def_limits.h"
#include "trocar/lua/scenario.h"
#include "trocar/lua/schema.h"

namespace trocar::lua {

class DeclReader {
 public:
  /// `index`: the table on the stack. `what`: "tissue 'wall'" for messages. `kind`: schema kind.
  /// Checks unknown and missing keys immediately.
  DeclReader(lua_State* L, int index, std::string what, const char* kind, SourceLine where,
             std::vector<Problem>* problems);

  bool has(const char* key) const;
  int type(const char* key) const;  // LUA_T* of the value (LUA_TNIL if absent)
  double number(const char* key, double fallback) const;
  /// Like number() with range checks; `lo_open`: value must be > lo (else >= lo).
  double number_in(const char* key, double fallback, double lo, bool lo_open, double hi,
                   bool hi_open) const;
  double positive(const char* key, double fallback) const { return number_in(key, fallback, 0, true, 1e300, false); }
  double non_negative(const char* key, double fallback) const { return number_in(key, fallback, 0, false, 1e300, false); }
  long integer(const char* key, long fallback, long lo, long hi) const;
  /// A number within its bound (trocar/def_limits.h): absent -> fallback; out of range ->
  /// "<what>: <key> <value> <unit> is out of range <range>", the tail create_world() reports.
  double bounded(const char* key, double fallback, const Bound& b) const;
  /// An integer within its bound (as bounded(); not an integer is reported as by integer()).
  long bounded_integer(const char* key, long fallback, const Bound& b) const;
  /// A point whose components are within `component` (reported as "<key>.x ...").
  Vec3 bounded_vec3(const char* key, const Vec3& fallback, const Bound& component) const;
  bool boolean(const char* key, bool fallback) const;
  std::string string(const char* key, const std::string& fallback = "") const;
  Vec3 vec3(const char* key, const Vec3& fallback) const;
  /// Registry reference to a function value (none if absent or wrong type, which is reported).
  LuaRef function(const char* key) const;
  /// Pushes the table at `key` and returns its absolute index, or 0 (nothing pushed) if absent or
  /// not a table (reported if present).
  int push_table(const char* key) const;

  void problem(const std::string& message) const;
  const std::string& what() const { return what_; }
  const SourceLine& where() const { return where_; }
  lua_State* L() const { return L_; }
  int index() const { return index_; }

 private:
  bool push(const char* key) const;  // pushes value; false (and pushes nothing) if nil
  void wrong_type(const char* key, const char* expected) const;
  lua_State* L_;
  int index_;
  std::string what_;
  SourceLine where_;
  std::vector<Problem>* problems_;
};

/// Reads a {x, y, z} array at stack index `idx`; false if it is not three numbers.
bool read_vec3(lua_State* L, int idx, Vec3* out);
/// Length of the array part (raw).
int array_length(lua_State* L, int idx);
/// Formats a number for messages (%g).
std::string fmt(double v);

}  // namespace trocar::lua
