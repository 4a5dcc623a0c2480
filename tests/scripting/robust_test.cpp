// Issue 14, hostile input at the scripting layer: one case per defect class, each with the hostile
// input as its fixture (docs/security.md).
#include <catch2/catch.hpp>

#include <sys/stat.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

#include "scenario_test_util.h"
#include "trocar/lua/sandbox.h"
#include "trocar/text_escape.h"

using namespace trocar::lua;
using test::all_problems;
using test::contains;

namespace {

namespace fs = std::filesystem;

// a scratch folder inside the data tree (so the data folder is found), removed at scope exit
struct Scratch {
  fs::path dir;
  Scratch() {
    std::string tmpl = std::string(TROCAR_BINARY_DIR) + "/robust-XXXXXX";
    if (char* p = ::mkdtemp(tmpl.data())) dir = p;
  }
  ~Scratch() {
    std::error_code ec;
    fs::remove_all(dir, ec);
  }
  std::string write(const std::string& name, const std::string& text) const {
    std::ofstream(dir / name, std::ios::binary) << text;
    return (dir / name).string();
  }
};

std::string error_of(Sandbox& sb, const std::string& code) {
  auto r = sb.run_string(code, "hostile.lua");
  return r.ok() ? std::string("(no error)") : r.error().message();
}

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

}  // namespace

TEST_CASE("robust 1: inputs that are not regular files or too large are refused, huge lattices "
          "are bounded by a memory estimate", "[robust][lua]") {
  // a device: read until memory ran out (std::bad_alloc) before
  LoadResult dev = load_scenario("/dev/zero", test::options());
  REQUIRE_FALSE(dev.ok());
  CHECK(contains(all_problems(dev), "not a regular file"));
  // a pipe
  Scratch s;
  const std::string fifo = (s.dir / "pipe.lua").string();
  REQUIRE(::mkfifo(fifo.c_str(), 0600) == 0);
  LoadResult pipe = load_scenario(fifo, test::options());
  CHECK(contains(all_problems(pipe), "not a regular file"));
  // a folder
  CHECK(contains(all_problems(load_scenario(s.dir.string(), test::options())), "folder"));
  // over the size cap
  const std::string big = s.write("big.lua", std::string(5u << 20, ' '));
  CHECK(contains(all_problems(load_scenario(big, test::options())), "too large"));
  // a lattice the schema accepts but no machine can hold: a clear problem, not an abort
  LoadResult huge = test::load(R"lua(scenario { name = "huge" }
tissue "wall" { material = "abdominal-wall", model = "wang-ch7", cubic = { nx = 500, ny = 500, nz = 500, spacing = 0.001 } }
)lua");
  REQUIRE_FALSE(huge.ok());
  INFO(all_problems(huge));
  CHECK(contains(all_problems(huge), "GiB"));
}

TEST_CASE("robust 2: no script escapes the instruction budget, wall-clock limits, string library "
          "protected, C work is charged", "[robust][lua][sandbox]") {
  SandboxLimits lim;
  lim.instruction_budget = 2'000'000;
  lim.callback_seconds = 10.0;
  {
    // the budget error reaches an xpcall message handler that loops (hooks are off there)
    Sandbox sb(lim);
    const auto t0 = std::chrono::steady_clock::now();
    const std::string m = error_of(sb, "xpcall(function() while true do end end, function(e) while true do end end)");
    CHECK(contains(m, "instruction budget"));
    CHECK(seconds_since(t0) < 5.0);
    // a handler that catches an ordinary error still runs, under the budget
    CHECK(sb.run_string("local ok, m = xpcall(error, function(e) return 'h:' .. e end, 'x'); assert(m == 'h:x')",
                        "ok.lua").ok());
  }
  {
    // a __tostring that loops, reached through the host's message handler
    Sandbox sb(lim);
    const auto t0 = std::chrono::steady_clock::now();
    error_of(sb, "error(setmetatable({}, {__tostring = function() while true do end end}))");
    CHECK(seconds_since(t0) < 5.0);
    // nested pcall/xpcall cannot swallow the stop either
    CHECK(contains(error_of(sb, "pcall(xpcall, function() while true do end end, function() while true do end end)"),
                   "instruction budget"));
  }
  {
    // wall clock per callback, with an instruction budget too large to matter
    SandboxLimits slow;
    slow.instruction_budget = std::int64_t{1} << 60;
    slow.callback_seconds = 0.3;
    Sandbox sb(slow);
    const auto t0 = std::chrono::steady_clock::now();
    CHECK(contains(error_of(sb, "while true do end"), "time limit per callback"));
    CHECK(seconds_since(t0) < 3.0);
    // and a total over the state's life
    SandboxLimits total = slow;
    total.callback_seconds = 0;
    total.session_seconds = 0.3;
    Sandbox sb2(total);
    CHECK(contains(error_of(sb2, "while true do end"), "time limit per session"));
    CHECK(contains(error_of(sb2, "local x = 0 for i = 1, 1e7 do x = x + i end"), "time limit per session"));
  }
  {
    Sandbox sb(lim);
    // the string metatable cannot be reached or changed
    CHECK(sb.run_string("assert(getmetatable('') == false)", "mt.lua").ok());
    CHECK(contains(error_of(sb, "string.rep = nil"), "read-only"));
    CHECK(sb.run_string("assert(('ab'):rep(2) == 'abab' and ('a-b'):find('-', 1, true) == 2)", "str.lua").ok());
    // a pattern whose backtracking would run for hours in C, beyond any hook
    const auto t0 = std::chrono::steady_clock::now();
    CHECK(contains(error_of(sb, "local s = string.rep('a', 100000) return s:find('.-.-.-.-.-b')"), "too costly"));
    CHECK(seconds_since(t0) < 5.0);
    // string C work is charged: a loop of large reps stops on the budget
    CHECK(contains(error_of(sb, "local s = string.rep('a', 1000000) for i = 1, 1000 do local _ = s:find('b', 1, true) end"),
                   "instruction budget"));
  }
  // sim.emit sizes are bounded (run time: a session calls it; here only the bound's message exists)
  Sandbox sb(lim);
  CHECK(sb.run_string("assert(type(string.format) == 'function')", "fmt.lua").ok());
}

TEST_CASE("robust 3: asset paths stay inside the scenario's folder and the data folder",
          "[robust][lua]") {
  auto problems_of = [](const std::string& mesh) {
    return all_problems(test::load("scenario { name = \"escape\" }\n"
                                   "tissue \"wall\" { material = \"abdominal-wall\", model = \"wang-ch7\", mesh = \"" +
                                   mesh + "\" }\n"));
  };
  const std::string abs = problems_of("/etc/passwd");
  CHECK(contains(abs, "absolute path"));
  CHECK_FALSE(contains(abs, "root:"));
  const std::string up = problems_of("../../../../../../etc/passwd");
  CHECK(contains(up, "'..'"));
  CHECK_FALSE(contains(up, "root:"));
  // a symbolic link inside the data folder that leads out
  Scratch s;
  const fs::path link = s.dir / "passwd.msh";
  fs::create_symlink("/etc/passwd", link);
  const std::string rel = fs::relative(link, TROCAR_SOURCE_DIR).generic_string();
  if (rel.rfind("..", 0) != 0) {  // the build folder is inside the source tree
    const std::string sym = problems_of(rel);
    CHECK(contains(sym, "outside"));
    CHECK_FALSE(contains(sym, "root:"));
  }
  // keyframe CSVs: relative to the scenario, confined the same way
  const std::string scen = s.write("traj.lua", R"lua(scenario { name = "traj" }
tissue "wall" { material = "abdominal-wall", model = "wang-ch7", cubic = { nx = 3, ny = 3, nz = 2, spacing = 0.01 } }
instrument "grasper" { kind = "grasper" }
trajectory "a" { instrument = "grasper", csv = "/etc/passwd" }
trajectory "b" { instrument = "grasper", csv = "../../../../../../../etc/passwd" }
)lua");
  LoadOptions o = test::options();
  const std::string traj = all_problems(load_scenario(scen, o));
  INFO(traj);
  CHECK(contains(traj, "absolute path"));
  CHECK(contains(traj, "'..'"));
  CHECK_FALSE(contains(traj, "root:"));
}

TEST_CASE("robust 4: integers from scenarios are range-checked before narrowing", "[robust][lua]") {
  // 2^32 + 1 used to become node 1, 2^31 + 1 passed check and failed run
  for (const char* n : {"4294967297", "2147483649", "0", "-1", "1.5", "9223372036854775807"}) {
    INFO(n);
    LoadResult r = test::load(std::string(R"lua(scenario { name = "narrow" }
tissue "wall" { material = "abdominal-wall", model = "wang-ch7", cubic = { nx = 3, ny = 3, nz = 2, spacing = 0.01 } }
region "r" { tissue = "wall", nodes = { )lua") + n + " } }\n");
    REQUIRE_FALSE(r.ok());
    CHECK(contains(all_problems(r), "nodes[1]"));
  }
}

TEST_CASE("robust 8: control characters are escaped for the terminal", "[robust]") {
  CHECK(trocar::escape_control("ok \x1b[2J\x1b]0;pwned\x07 done") == "ok \\x1b[2J\\x1b]0;pwned\\x07 done");
  CHECK(trocar::escape_control("a\nb") == "a\\x0ab");
  CHECK(trocar::escape_control("a\nb", true) == "a\nb");
  CHECK(trocar::escape_control("\xc2\x9b" "31m") == "\\xc2\\x9b31m");  // C1 CSI in UTF-8
  CHECK(trocar::escape_control("caf\xc3\xa9\t1") == "caf\xc3\xa9\t1");  // UTF-8 and tabs pass
  // `check` prints a scenario's error text escaped
  const std::string exe = std::string(TROCAR_BINARY_DIR) + "/apps/trocar";
  if (!std::ifstream(exe)) {
    WARN("trocar executable not built; skipping the command-line part");
    return;
  }
  Scratch s;
  const std::string bad = s.write("esc.lua", "error('\\27[31mred\\27[0m')\n");
  const std::string out = (s.dir / "out.txt").string();
  const std::string cmd = exe + " check --data " TROCAR_SOURCE_DIR " " + bad + " > " + out + " 2>&1";
  CHECK(std::system(cmd.c_str()) != 0);
  std::ifstream in(out);
  const std::string text((std::istreambuf_iterator<char>(in)), {});
  CHECK(contains(text, "\\x1b[31mred"));
  CHECK(text.find('\x1b') == std::string::npos);
}
