// docs/authoring.md lists every declaration key and function, and the binding has exactly those:
// the test parses the reference tables and compares them with the schema and with the names the
// live Lua state binds (declaration functions, handlers, sim.*, effects).
#include <catch2/catch.hpp>

#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "scenario_test_util.h"
#include "trocar/lua/effects.h"
#include "trocar/def_limits.h"
#include "trocar/lua/schema.h"

using namespace trocar::lua;

namespace {

std::string read_doc() {
  std::ifstream in(TROCAR_SOURCE_DIR "/docs/authoring.md");
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

std::string trim(const std::string& s) {
  const auto a = s.find_first_not_of(' ');
  if (a == std::string::npos) return "";
  return s.substr(a, s.find_last_not_of(' ') - a + 1);
}

// text between the first pair of backticks of a table row's first cell
std::string first_code(const std::string& row) {
  const auto a = row.find('`');
  if (a == std::string::npos) return "";
  const auto b = row.find('`', a + 1);
  return b == std::string::npos ? "" : row.substr(a + 1, b - a - 1);
}

struct Reference {
  std::map<std::string, std::map<std::string, bool>> keys;  // kind -> key -> required
  std::map<std::string, std::map<std::string, std::string>> ranges;  // kind -> key -> range cell
  std::set<std::string> declarations, handlers, sim, effects;
};

Reference parse_reference(const std::string& doc) {
  Reference ref;
  const auto start = doc.find("## Part 2: reference");
  REQUIRE(start != std::string::npos);
  std::istringstream in(doc.substr(start));
  std::string line, section, heading;
  while (std::getline(in, line)) {
    if (line.rfind("### ", 0) == 0) {
      section = line.substr(4);
      heading.clear();
      continue;
    }
    if (line.rfind("#### ", 0) == 0) {
      heading = line.substr(5);
      continue;
    }
    if (line.rfind("| `", 0) != 0) continue;
    const std::string code = first_code(line);
    if (section == "Declarations" && !heading.empty()) {
      // | `key` | type | yes/no | meaning | range |
      std::vector<std::string> cells;
      std::string cell;
      std::istringstream cs(line.substr(1));
      while (std::getline(cs, cell, '|')) cells.push_back(cell);
      REQUIRE(cells.size() >= 5);
      ref.keys[heading][code] = cells[2].find("yes") != std::string::npos;
      ref.ranges[heading][code] = trim(cells[4]);
    } else if (section == "Functions") {
      const std::string name = code.substr(0, code.find_first_of(" ("));
      if (heading == "Declaration functions") ref.declarations.insert(name);
      else if (heading == "Handlers") ref.handlers.insert(name);
      else if (heading == "sim") ref.sim.insert(name.rfind("sim.", 0) == 0 ? name.substr(4) : name);
      else if (heading == "Effects") ref.effects.insert(name);
    }
  }
  return ref;
}

std::set<std::string> as_set(const std::vector<std::string>& v) { return {v.begin(), v.end()}; }

}  // namespace

TEST_CASE("reference: every declaration key in docs/authoring.md exists in the schema and vice versa",
          "[lua][docs]") {
  const Reference ref = parse_reference(read_doc());
  std::set<std::string> spec_kinds;
  for (const DeclSpec& spec : declaration_specs()) {
    spec_kinds.insert(spec.kind);
    INFO("kind " << spec.kind);
    REQUIRE(ref.keys.count(spec.kind) == 1);
    const auto& doc_keys = ref.keys.at(spec.kind);
    std::map<std::string, bool> spec_keys;
    for (const KeySpec& k : spec.keys) spec_keys[k.name] = k.required;
    CHECK(doc_keys == spec_keys);
  }
  std::set<std::string> doc_kinds;
  for (const auto& [kind, keys] : ref.keys) doc_kinds.insert(kind);
  CHECK(doc_kinds == spec_kinds);
}

TEST_CASE("reference: every function in docs/authoring.md is bound and every bound function is documented",
          "[lua][docs]") {
  const Reference ref = parse_reference(read_doc());
  CHECK(ref.declarations == as_set(declaration_functions()));
  CHECK(ref.handlers == as_set(handler_functions()));
  CHECK(ref.sim == as_set(sim_functions()));
  CHECK(ref.effects == as_set(effect_names()));

  // the live state: globals that are functions beyond the safe Lua base, and the sim table
  std::string code = "scenario { name = 'probe' }\n"
                     "local base = { assert=1, error=1, ipairs=1, next=1, pairs=1, pcall=1, print=1, rawequal=1,\n"
                     "  rawget=1, rawlen=1, rawset=1, select=1, setmetatable=1, getmetatable=1, tonumber=1,\n"
                     "  tostring=1, type=1, xpcall=1, load=1, collectgarbage=1, require=1 }\n"
                     "local documented = {";
  for (const auto& n : ref.declarations) code += "['" + n + "']=1,";
  for (const auto& n : ref.handlers) code += "['" + n + "']=1,";
  code += "}\nlocal sim_documented = {";
  for (const auto& n : ref.sim) code += "['" + n + "']=1,";
  code += "}\n"
          "for k, v in pairs(_G) do\n"
          "  if type(v) == 'function' and not base[k] and not documented[k] then error('undocumented global ' .. k) end\n"
          "end\n"
          "for k in pairs(documented) do if type(rawget(_G, k)) ~= 'function' then error('not bound: ' .. k) end end\n"
          "for k, v in pairs(sim) do if not sim_documented[k] then error('undocumented sim.' .. k) end end\n"
          "for k in pairs(sim_documented) do if type(sim[k]) ~= 'function' then error('not bound: sim.' .. k) end end\n"
          "step 's' { instruction = 'i', done = function() return true end }\n";
  LoadResult r = test::load(code, "probe.lua");
  // the only expected problem is the missing tissue-free scene? no: a scene without tissues is valid
  INFO(test::all_problems(r));
  CHECK(r.ok());
}

TEST_CASE("reference: the documented ranges are the engine's bounds table, and every bound is documented",
          "[lua][docs]") {
  const Reference ref = parse_reference(read_doc());
  std::set<const trocar::Bound*> documented;
  for (const DeclSpec& spec : declaration_specs())
    for (const KeySpec& k : spec.keys) {
      INFO(spec.kind << "." << k.name);
      const trocar::Bound* b = key_bound(spec.kind, k.name);
      REQUIRE(ref.ranges.count(spec.kind) == 1);
      REQUIRE(ref.ranges.at(spec.kind).count(k.name) == 1);
      CHECK(ref.ranges.at(spec.kind).at(k.name) == (b ? trocar::range_text(*b) : std::string()));
      if (b) documented.insert(b);
    }
  for (const trocar::BoundEntry& e : trocar::all_bounds()) {
    INFO("bound " << e.decl << "." << e.bound->key);
    CHECK(documented.count(e.bound) == 1);
  }
}
