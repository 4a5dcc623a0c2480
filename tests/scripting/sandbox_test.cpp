// Sandbox: every escape the issue lists is refused, runaway loops and memory bombs are stopped,
// and error messages carry file:line.
#include <catch2/catch.hpp>

#include <string>

#include "trocar/lua/sandbox.h"

using trocar::lua::Sandbox;
using trocar::lua::SandboxLimits;

namespace {

std::string error_of(Sandbox& sb, const std::string& code) {
  auto r = sb.run_string(code, "escape.lua");
  return r.ok() ? std::string("(no error)") : r.error().message();
}

bool contains(const std::string& s, const std::string& part) {
  return s.find(part) != std::string::npos;
}

const char* kLibDir = TROCAR_SOURCE_DIR "/tests/scripting/data/lib";

}  // namespace

TEST_CASE("sandbox: dangerous libraries and functions are absent", "[lua][sandbox]") {
  Sandbox sb;
  // each name must be nil inside the sandbox
  for (const char* expr : {"io", "os", "package", "debug", "dofile", "loadfile", "string.dump",
                           "coroutine", "warn"}) {
    INFO(expr);
    const std::string code = std::string("assert(") + expr + " == nil, 'present')";
    CHECK(sb.run_string(code, "probe.lua").ok());
  }
  // and using them fails with a message naming the line
  const std::string m = error_of(sb, "local x = 1\nio.open('/etc/passwd')");
  CHECK(contains(m, "escape.lua:2:"));
  CHECK(contains(error_of(sb, "os.execute('true')"), "os"));
  CHECK(contains(error_of(sb, "package.loadlib('libc.so.6', 'system')"), "package"));
  CHECK(contains(error_of(sb, "debug.sethook()"), "debug"));
  CHECK(contains(error_of(sb, "dofile('x.lua')"), "dofile"));
  CHECK(contains(error_of(sb, "loadfile('x.lua')"), "loadfile"));
}

TEST_CASE("sandbox: the safe libraries work", "[lua][sandbox]") {
  Sandbox sb;
  CHECK(sb.run_string("assert(string.format('%d', 3) == '3'); assert(math.sqrt(4) == 2);"
                      "assert(table.concat({1,2}, ',') == '1,2'); assert(utf8.len('ab') == 2);"
                      "assert(select('#', pcall(error, 'x')) == 2); assert(type(trocar.time()) == 'number')",
                      "safe.lua")
            .ok());
  // xpcall with a handler, both outcomes
  CHECK(sb.run_string("local ok, m = xpcall(error, function(e) return 'h:' .. tostring(e) end, 'x');"
                      "assert(ok == false and m == 'h:x');"
                      "local ok2, a, b = xpcall(function(p, q) return p + q, 7 end, print, 2, 3);"
                      "assert(ok2 == true and a == 5 and b == 7)", "xpcall.lua")
            .ok());
  sb.set_time(2.5);
  CHECK(sb.run_string("assert(trocar.time() == 2.5)", "time.lua").ok());
}

TEST_CASE("sandbox: binary chunks are refused", "[lua][sandbox]") {
  Sandbox sb;
  // a text chunk through load works
  CHECK(sb.run_string("assert(load('return 1 + 1')() == 2)", "load.lua").ok());
  // a binary chunk (starts with ESC 'Lua') is refused, even when the mode asks for it
  CHECK(sb.run_string("local f, e = load('\\27Lua\\84\\0', 'bin', 'b'); assert(f == nil);"
                      "assert(e:find('binary'))", "bin.lua").ok());
  CHECK(sb.run_string("local f, e = load('\\27Lua\\84\\0'); assert(f == nil);"
                      "assert(e:find('binary'))", "bin2.lua").ok());
  // function readers are refused too (they could assemble a binary chunk piecewise)
  CHECK(sb.run_string("local f = load(function() return nil end); assert(f == nil)", "rd.lua").ok());
  // the top-level file itself cannot be a binary chunk
  auto r = sb.run_string(std::string("\x1bLua\x54\x00", 6), "binary.lua");
  REQUIRE_FALSE(r.ok());
  CHECK(contains(r.error().message(), "binary"));
}

TEST_CASE("sandbox: require only finds modules in the library folder", "[lua][sandbox]") {
  Sandbox sb(SandboxLimits{}, kLibDir);
  CHECK(sb.run_string("local m = require('helper'); assert(m.answer == 42);"
                      "assert(require('helper') == m)", "req.lua").ok());
  CHECK(contains(error_of(sb, "require('../sandbox_test')"), "module names"));
  CHECK(contains(error_of(sb, "require('/etc/passwd')"), "module names"));
  CHECK(contains(error_of(sb, "require('..helper')"), "module names"));
  CHECK(contains(error_of(sb, "require('nosuchmodule')"), "not found in the scenario library"));
  Sandbox no_lib;
  CHECK(contains(error_of(no_lib, "require('helper')"), "not available"));
}

TEST_CASE("sandbox: an infinite loop is stopped by the instruction budget", "[lua][sandbox]") {
  SandboxLimits lim;
  lim.instruction_budget = 200000;
  Sandbox sb(lim);
  const std::string m = error_of(sb, "local i = 0\nwhile true do\n i = i + 1\nend");
  CHECK(contains(m, "instruction budget"));
  CHECK(contains(m, "escape.lua:"));
  // pcall cannot swallow the stop
  CHECK(contains(error_of(sb, "while true do pcall(function() while true do end end) end"),
                 "instruction budget"));
  // the state is usable afterwards, with a fresh budget
  CHECK(sb.run_string("local s = 0 for i = 1, 1000 do s = s + i end assert(s == 500500)", "ok.lua")
            .ok());
  // a callback gets its own budget and names its context
  REQUIRE(sb.run_string("function spin()\n  while true do end\nend", "def.lua").ok());
  auto r = sb.call_global("spin", "during step 'grasp'");
  REQUIRE_FALSE(r.ok());
  CHECK(contains(r.error().message(), "def.lua:2:"));
  CHECK(contains(r.error().message(), "during step 'grasp'"));
}

TEST_CASE("sandbox: a memory bomb is stopped by the allocator limit", "[lua][sandbox]") {
  SandboxLimits lim;
  lim.memory_bytes = 8u << 20;
  Sandbox sb(lim);
  const std::string m = error_of(sb, "local t = {}\nfor i = 1, 1e8 do t[i] = string.rep('x', 64) .. i end");
  CHECK(contains(m, "memory limit"));
  CHECK(contains(error_of(sb, "local s = string.rep('x', 1 << 30)"), "memory limit"));
  CHECK(contains(error_of(sb, "while true do pcall(string.rep, 'x', 1 << 30) end"), "memory limit"));
  CHECK(sb.memory_peak() <= lim.memory_bytes);
  CHECK(sb.run_string("local t = {} for i = 1, 100 do t[i] = i end", "after.lua").ok());
}

TEST_CASE("sandbox: errors carry file:line", "[lua][sandbox]") {
  Sandbox sb;
  CHECK(contains(error_of(sb, "local a = 1\n\nerror('boom')"), "escape.lua:3: boom"));
  CHECK(contains(error_of(sb, "local a = \n\n = 2"), "escape.lua:3:"));  // syntax error
  CHECK(contains(error_of(sb, "local t = nil\nlocal x = t.field"), "escape.lua:2:"));
  CHECK(contains(error_of(sb, "setmetatable({}, {__gc = function() end})"), "__gc"));
  CHECK(contains(error_of(sb, "collectgarbage('stop')"), "not allowed"));
}
