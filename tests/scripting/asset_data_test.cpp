// asset_data(PATH): a data-only Lua file under the data folder, confined like mesh paths, text
// only, run in an empty environment; the anatomy library reads its manifests through it.
#include <catch2/catch.hpp>

#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>

#include "scenario_test_util.h"

using namespace trocar::lua;
using test::contains;

namespace {

namespace fs = std::filesystem;

// A data folder of its own (assets/materials.lua copied in), so the test writes nothing into the
// source tree.
struct TempRoot {
  std::string path;
  TempRoot() {
    std::string tmpl = (fs::temp_directory_path() / "trocar-asset-data-XXXXXX").string();
    if (char* p = ::mkdtemp(tmpl.data())) path = p;
    fs::create_directories(path + "/assets");
    fs::copy_file(std::string(TROCAR_SOURCE_DIR) + "/assets/materials.lua", path + "/assets/materials.lua");
  }
  ~TempRoot() {
    std::error_code ec;
    fs::remove_all(path, ec);
  }
  void write(const std::string& rel, const std::string& text) const { std::ofstream(path + "/" + rel) << text; }
  std::string first_problem(const std::string& code) const {
    LoadOptions o;
    o.data_root = path;
    LoadResult r = load_scenario_string(code, "d.lua", o);
    return r.problems.empty() ? std::string("(loaded)") : r.problems[0].text();
  }
};

std::string first_problem(const std::string& code) {
  LoadResult r = test::load(code, "d.lua");
  return r.problems.empty() ? std::string("(loaded)") : r.problems[0].text();
}

}  // namespace

TEST_CASE("asset_data: a committed manifest reads as a table", "[lua][asset_data]") {
  LoadResult r = test::load(
      "local m = asset_data('assets/anatomy/inguinal_right/manifest.lua')\n"
      "scenario { name = m.format .. '_' .. m.side .. '_' .. #m.structures }\n"
      "step 's' { instruction = 'i', done = function() return true end }\n");
  INFO(test::all_problems(r));
  REQUIRE(r.ok());
  CHECK(contains(r.scenario->info.name, "trocar-anatomy-1_right_"));
}

TEST_CASE("asset_data: paths outside the data folders, missing files and code are refused", "[lua][asset_data]") {
  CHECK(contains(first_problem("local m = asset_data('../etc/passwd')"), "asset_data"));
  CHECK(contains(first_problem("local m = asset_data('/etc/passwd')"), "asset_data"));
  CHECK(contains(first_problem("local m = asset_data('assets/no_such.lua')"), "asset_data"));
  CHECK(contains(first_problem("local m = asset_data(42)"), "asset_data needs a path"));
  // a data file may build tables, nothing else: no globals, no functions of the sandbox
  TempRoot root;
  root.write("assets/code.lua", "return { x = os and os.exit() or print('x') }\n");
  CHECK(contains(root.first_problem("local m = asset_data('assets/code.lua')"), "attempt to call a nil value"));
  root.write("assets/syntax.lua", "return { x = }\n");
  CHECK(contains(root.first_problem("local m = asset_data('assets/syntax.lua')"), "assets/syntax.lua:1:"));
  // bytecode is not text: refused by the loader (mode "t")
  root.write("assets/bytecode.lua", std::string("\x1bLua\x54", 5) + "garbage");
  CHECK(contains(root.first_problem("local m = asset_data('assets/bytecode.lua')"), "binary"));
  // a loop in a data file is stopped by the sandbox's budget
  root.write("assets/loop.lua", "local t = {} while true do t[1] = 1 end\n");
  CHECK(root.first_problem("local m = asset_data('assets/loop.lua')") != "(loaded)");
  // and a good one reads
  root.write("assets/ok.lua", "return { name = 'fine', n = 3 }\n");
  CHECK(root.first_problem("local m = asset_data('assets/ok.lua')\nscenario { name = m.name }\n"
                           "step 's' { instruction = 'i', done = function() return true end }\n") == "(loaded)");
}
