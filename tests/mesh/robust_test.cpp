// Issue 14 at the mesh decoder: overflow-safe counts, messages that say what is wrong with a value
// (not "zero volume" for overflowing coordinates) and never quote the file (docs/security.md).
#include <catch2/catch.hpp>

#include <string>

#include "trocar/mesh_builders.h"
#include "trocar/mesh_io.h"

using namespace trocar;

namespace {

bool contains(const std::string& s, const std::string& part) { return s.find(part) != std::string::npos; }

const std::string kTet = R"($MeshFormat
4.1 0 8
$EndMeshFormat
$Nodes
1 4 1 4
3 1 0 4
1
2
3
4
0 0 0
1 0 0
0 1 0
0 0 1
$EndNodes
$Elements
1 1 1 1
3 1 4 1
1 1 2 3 4
$EndElements
)";

std::string replaced(std::string s, const std::string& from, const std::string& to) {
  s.replace(s.find(from), from.size(), to);
  return s;
}

std::string error_of(const std::string& text) {
  auto m = parse_gmsh(text, "hostile.msh");
  return m.ok() ? "(loaded)" : m.error().message();
}

}  // namespace

TEST_CASE("robust 5: Gmsh block counts cannot overflow the header check", "[robust][mesh]") {
  REQUIRE(parse_gmsh(kTet, "ok.msh").ok());
  CHECK(contains(error_of(replaced(kTet, "3 1 0 4", "3 1 0 9223372036854775807")), "exceeds"));
  CHECK(contains(error_of(replaced(kTet, "3 1 4 1", "3 1 4 9223372036854775807")), "exceeds"));
  CHECK(contains(error_of(replaced(kTet, "1 4 1 4", "1 9000000000000000000 1 4")), "GiB"));
  CHECK(contains(error_of(replaced(kTet, "1 4 1 4", "1 99999999999999999999 1 4")), "64-bit range"));
}

TEST_CASE("robust 9: overflowing coordinates are named as such, not as zero volume", "[robust][mesh]") {
  const std::string m = error_of(replaced(kTet, "0 0 1\n", "0 0 1e300\n"));
  CHECK(contains(m, "hostile.msh:14"));
  CHECK(contains(m, "1e6 m"));
  CHECK_FALSE(contains(m, "zero volume"));
  // a scale that overflows them
  auto scaled = parse_gmsh(kTet, "scaled.msh", 1e305);
  REQUIRE_FALSE(scaled.ok());
  CHECK(contains(scaled.error().message(), "scale"));
}

TEST_CASE("robust 3: Gmsh messages never quote the file", "[robust][mesh]") {
  CHECK_FALSE(contains(error_of("root:x:0:0:root:/root:/bin/bash\n"), "root"));
  CHECK_FALSE(contains(error_of(replaced(kTet, "0 1 0\n", "0 hunter2 0\n")), "hunter2"));
  CHECK_FALSE(contains(error_of(replaced(kTet, "$EndNodes", "secret-line")), "secret"));
  CHECK(contains(error_of("$MeshFormat\n" + std::string(200000, '7') + "\n"), "hostile.msh:2"));
}

TEST_CASE("robust 1: lattices are bounded by a memory estimate before allocation", "[robust][mesh]") {
  CubicLatticeDef d;
  d.nx = d.ny = d.nz = 500;  // 125 M nodes: accepted by the schema, beyond any machine's tissue budget
  auto m = build_cubic_lattice(d);
  REQUIRE_FALSE(m.ok());
  CHECK(contains(m.error().message(), "GiB"));
  GridDef g;
  g.nx = g.ny = 100000;
  CHECK_FALSE(build_grid(g).ok());
}
