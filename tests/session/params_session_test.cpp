// Scenario parameters at the session layer: the values a session ran with are stored (event
// `param`) and read back for replay; `trocar run|check|inspect --param` pass them on, and a wrong
// one is refused before anything runs.
#include <catch2/catch.hpp>

#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <memory>
#include <sstream>
#include <string>

#include "scenario_test_util.h"
#include "trocar/session/replay.h"
#include "trocar/session/session.h"

using namespace trocar;
using namespace trocar::lua;
using namespace trocar::session;
using test::contains;

namespace {

namespace fs = std::filesystem;

struct TempDir {
  std::string path;
  TempDir() {
    std::string tmpl = (fs::temp_directory_path() / "trocar-params-XXXXXX").string();
    if (char* p = ::mkdtemp(tmpl.data())) path = p;
  }
  ~TempDir() {
    std::error_code ec;
    fs::remove_all(path, ec);
  }
};

std::string read(const std::string& path) {
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// The tutorial with two parameters in front (the scene does not use them: this is about storing).
std::string tutorial_with_params() {
  std::string code = read(TROCAR_SOURCE_DIR "/scenarios/tutorial/lift_sheet.lua");
  return "local side = param 'side' { default = 'right', choices = { 'right', 'left' } }\n"
         "local lift = param 'lift' { default = 0.01, min = 0.001, max = 0.05 }\n" +
         code;
}

// Runs `trocar ARGS`, returns (exit code, stdout + stderr).
std::pair<int, std::string> run_cli(const std::string& args) {
  const std::string exe = std::string(TROCAR_BINARY_DIR) + "/apps/trocar";
  TempDir out;
  const std::string log = out.path + "/out.txt";
  const int rc = std::system((exe + " " + args + " > " + log + " 2>&1").c_str());
  return {WIFEXITED(rc) ? WEXITSTATUS(rc) : -1, read(log)};
}

}  // namespace

TEST_CASE("params: a session stores the values it ran with, and replay reads them back",
          "[session][params]") {
  TempDir dir;
  LoadOptions o = test::options();
  o.params = {{"side", "left"}};
  LoadResult r = load_scenario_string(tutorial_with_params(), "tutorial_params.lua", o);
  INFO(test::all_problems(r));
  REQUIRE(r.ok());
  SessionOptions so;
  so.db_path = dir.path + "/s.db";
  so.progress_interval = 0;
  so.print = [](const std::string&) {};
  auto run = run_session(*r.scenario, so);
  REQUIRE(run.ok());
  REQUIRE(run->session_id > 0);
  auto stored = stored_params(so.db_path, run->session_id);
  REQUIRE(stored.ok());
  CHECK(stored->size() == 2);
  CHECK(stored->at("side") == "left");
  CHECK(stored->at("lift") == "0.01");  // the default is stored too: the scene is fully known
  // a session that does not exist, and a database that does not exist: clear errors
  CHECK_FALSE(stored_params(dir.path + "/none.db", 1).ok());
}

TEST_CASE(
    "params: trocar inspect lists parameters, tissues and region kinds, --param reaches the scene",
    "[session][params][cli]") {
  TempDir dir;
  // a scenario file inside the data tree is not needed: --data names it
  const std::string file = dir.path + "/p.lua";
  {
    std::ofstream f(file);
    f << "scenario { name = 'p' }\n"
         "local n = param 'n' { default = 3, min = 2, max = 6, description = 'nodes along x' }\n"
         "tissue 'bone' { material = 'abdominal-wall', cubic = { nx = 2, ny = 2, nz = 2, spacing = "
         "0.01 },\n"
         "                fixed = { min = { -1, -1, -1 }, max = { 1, 1, 1 } } }\n"
         "tissue 'wall' { material = 'abdominal-wall', model = 'wang-ch7', cubic = { nx = n, ny = "
         "3, nz = 2, spacing = 0.01 } }\n"
         "region 'doom' { kind = 'danger', label = 'triangle of doom', sphere = { center = { 0, 0, "
         "0 }, radius = 0.01 } }\n"
         "port 'p' { position = { 0, 0.1, 0.1 } }\n"
         "instrument 'g' { port = 'p', tip = { 0, 0.03, 0.03 } }\n"
         "step 's' { instruction = 'i', done = function() return true end }\n";
  }
  const std::string data = " --data " TROCAR_SOURCE_DIR;
  auto [rc, out] = run_cli("inspect " + file + data + " --json --param n=5");
  INFO(out);
  REQUIRE(rc == 0);
  CHECK(contains(
      out, R"("params":[{"name":"n","type":"number","value":"5","default":"3","given":true)"));
  CHECK(contains(out, R"("name":"wall","model":"wang-ch7")"));
  CHECK(contains(out, R"("nodes":30,)"));  // 5 x 3 x 2: the parameter reached the builder
  CHECK(contains(out, R"("rigid_bodies":["bone"])"));
  CHECK(contains(out, R"({"name":"doom","kind":"danger","label":"triangle of doom")"));
  // the text form names the same things
  std::tie(rc, out) = run_cli("inspect " + file + data);
  CHECK(rc == 0);
  CHECK(contains(out, "nodes along x"));
  CHECK(contains(out, "danger"));
  // wrong parameters are refused before anything is built or run
  std::tie(rc, out) = run_cli("inspect " + file + data + " --param m=5");
  CHECK(rc == 1);
  CHECK(contains(out, "declares no parameter 'm'"));
  std::tie(rc, out) = run_cli("check " + file + data + " --param n=9");
  CHECK(rc == 1);
  CHECK(contains(out, "p.lua:2: param 'n': 9 is outside [2, 6]"));
  std::tie(rc, out) = run_cli("run " + file + data + " --db none --param n");
  CHECK(rc == 2);
  CHECK(contains(out, "expected NAME=VALUE"));
  std::tie(rc, out) = run_cli("run " + file + data + " --db none --param n=4 --param n=5");
  CHECK(rc == 2);
  CHECK(contains(out, "given twice"));
}
