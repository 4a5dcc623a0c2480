// The `sim` table: run-time queries and actions for conditions and handlers.
#pragma once

#include <lua.hpp>

namespace trocar::lua {
class ProcedureRunner;

namespace detail {
/// Registry key of the running procedure (light userdata; absent outside a run).
inline constexpr const char* kRunnerKey = "trocar.runner";
void set_runner(lua_State* L, ProcedureRunner* runner);
}  // namespace detail
}  // namespace trocar::lua
