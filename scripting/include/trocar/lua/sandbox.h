// Sandbox: a Lua 5.4 state that scenario authors cannot use to reach the machine.
//
// What a script gets: the safe base functions (assert, error, ipairs, next, pairs, pcall, print,
// rawequal, rawget, rawlen, rawset, select, setmetatable, getmetatable, tonumber, tostring, type,
// xpcall, load in text mode only, a limited collectgarbage), the string, table, math and utf8
// libraries, `require` restricted to one library folder, and `trocar.time()`. Nothing else: no io,
// os, package, debug, dofile or loadfile, and no binary chunks anywhere.
//
// Every entry into Lua (the scenario chunk, each callback) runs under an instruction budget counted
// by a count hook, so a runaway loop stops with an error instead of hanging the session, and under
// a memory limit enforced by the allocator, so a memory bomb stops with an error instead of taking
// the process down. No script can escape the budget: message handlers (xpcall) run under it and
// never after it fired, the C work of string functions and sim.* calls is charged to it, and
// every entry also has a wall-clock limit, with a total over the state's life (one session).
// The string metatable is protected (getmetatable("") returns false) and the `string` table is
// read-only. Errors come back as Result values whose message starts with "file:line:".
//
// Threading: a Sandbox is used from one thread (the script thread), never the haptic thread.
#pragma once

#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>

#include "trocar/result.h"

struct lua_State;

namespace trocar::lua {

struct SandboxLimits {
  std::size_t memory_bytes = 64u << 20;          // bytes the whole state may hold
  std::int64_t instruction_budget = 20'000'000;  // VM instructions per entry into Lua
  double callback_seconds = 5.0;                 // s of wall clock per entry into Lua (0 = none)
  double session_seconds = 900.0;                // s of wall clock over all entries (0 = none)
};

class Sandbox {
 public:
  /// `library_dir`: the only folder `require` searches ("" disables require).
  explicit Sandbox(SandboxLimits limits = {}, std::string library_dir = "");
  ~Sandbox();
  Sandbox(const Sandbox&) = delete;
  Sandbox& operator=(const Sandbox&) = delete;

  lua_State* state() { return L_; }
  const SandboxLimits& limits() const { return limits_; }
  const std::string& library_dir() const { return library_dir_; }

  /// Loads a text chunk from a file and runs it with `nresults` results left on the stack.
  /// The chunk is named by `display_name` (what error messages print; default: the path).
  Result<void> run_file(const std::string& path, int nresults = 0,
                        const std::string& display_name = "");
  /// Same for a string; `chunk_name` is what messages print as the file.
  Result<void> run_string(const std::string& code, const std::string& chunk_name,
                          int nresults = 0);
  /// Calls the function below `nargs` arguments on the stack, with a fresh instruction budget.
  /// On error the stack is left without the function and arguments, and the message is
  /// "<lua message> (<context>)" when a context (e.g. "during step 'grasp'") is given.
  Result<void> call(int nargs, int nresults, const std::string& context = "");

  /// Calls the global function `name` without arguments (a convenience for hosts and tests).
  Result<void> call_global(const std::string& name, const std::string& context = "");

  /// Wall-clock seconds spent in Lua so far (all entries).
  double script_seconds() const;
  /// Bytes currently allocated by the state, and the peak.
  std::size_t memory_used() const;
  std::size_t memory_peak() const;
  /// Lifts (true) or restores (false) the memory limit; used while C++ reads declarations so that
  /// raw table reads cannot fail halfway.
  void set_unlimited_memory(bool unlimited);
  /// Simulated time that trocar.time() returns, s.
  void set_time(double seconds);

  struct Alloc;

 private:
  Result<void> finish_load(int status, int nresults);
  SandboxLimits limits_;
  std::string library_dir_;
  std::unique_ptr<Alloc> alloc_;
  lua_State* L_ = nullptr;
};

/// Charges `n` instruction equivalents of C work (e.g. bytes a sim.* call handles) to the current
/// entry's budget; raises the budget error (a Lua error) when it is exceeded. No-op on foreign
/// states. Call only where a Lua error may be raised.
void charge_instructions(lua_State* L, std::int64_t n);

/// The sandbox that owns a state (set when the state is created); nullptr for foreign states.
Sandbox* sandbox_of(lua_State* L);

}  // namespace trocar::lua
