// `trocar mesh info|tet` and `trocar asset` on the command line: exit codes, JSON fields, the
// unit warning, and errors naming the file.
#include <catch2/catch.hpp>

#include <sys/wait.h>

#include <cstdio>
#include <filesystem>
#include <string>

#include "assets_test_util.h"

using namespace trocar::test;

namespace {

// runs a shell command, stdout and stderr together; returns the exit status
int run(const std::string& cmd, std::string& out) {
  out.clear();
  FILE* p = ::popen((cmd + " 2>&1").c_str(), "r");
  if (!p) return -1;
  char buf[4096];
  std::size_t n;
  while ((n = std::fread(buf, 1, sizeof buf, p)) > 0) out.append(buf, n);
  const int st = ::pclose(p);
  return WIFEXITED(st) ? WEXITSTATUS(st) : -1;
}

const std::string kTrocar = TROCAR_CLI;
std::string src(const std::string& rel) {
  return std::string(TROCAR_SOURCE_DIR) + "/" + rel;
}
bool contains(const std::string& s, const std::string& part) {
  return s.find(part) != std::string::npos;
}

}  // namespace

TEST_CASE("cli: mesh info --json on a committed anatomy surface and volume", "[assets][cli]") {
  std::string out;
  REQUIRE(run(kTrocar + " mesh info " +
                  src("assets/anatomy/inguinal_right/surfaces/vas_deferens.obj") + " --json",
              out) == 0);
  CHECK(contains(out, "\"kind\": \"surface\""));
  CHECK(contains(out, "\"closed\": true"));
  CHECK(contains(out, "\"self_intersections\": 0"));
  CHECK(contains(out, "\"units_guess\": \"m\""));
  CHECK(contains(out, "\"tetrahedra\": 0"));
  REQUIRE(run(kTrocar + " mesh info " + src("assets/anatomy/inguinal_right/volumes/iliopsoas.msh") +
                  " --json",
              out) == 0);
  CHECK(contains(out, "\"kind\": \"volume\""));
  CHECK_FALSE(contains(out, "\"tetrahedra\": 0,"));
}

TEST_CASE("cli: a mesh in mm where m are expected warns with the guessed unit",
          "[assets][cli][bad]") {
  std::string out;
  const std::string stl = src("assets/meshes/organ_ellipsoid.stl");  // 0.12 m across
  REQUIRE(run(kTrocar + " mesh info " + stl + " --scale 1000 --json", out) == 0);
  CHECK(contains(
      out, stl + ": warning: the mesh is 120 across, too large for metres (guessed unit: mm)"));
  CHECK(contains(out, "pass --scale 0.001"));
  CHECK(contains(out, "\"units_guess\": \"mm\""));
  REQUIRE(run(kTrocar + " mesh info " + stl + " --json", out) == 0);
  CHECK_FALSE(contains(out, "warning"));
}

TEST_CASE("cli: mesh tet makes a volume, refuses an open surface and names a missing file",
          "[assets][cli][bad]") {
  ScratchDir dir;
  std::string out;
  REQUIRE(run(kTrocar + " mesh tet " + src("assets/meshes/organ_ellipsoid.stl") + " --out " +
                  dir.file("organ.msh"),
              out) == 0);
  CHECK(contains(out, "tetrahedra"));
  REQUIRE(run(kTrocar + " mesh info " + dir.file("organ.msh") + " --json", out) == 0);
  CHECK(contains(out, "\"closed\": true"));
  // a 2D mesh of two triangles: open
  const std::string open = src("tests/data/meshes/two_triangles.msh");
  CHECK(run(kTrocar + " mesh tet " + open + " --out " + dir.file("open.msh"), out) == 1);
  CHECK(contains(out, open + ": open surface: 4 boundary edges"));
  CHECK_FALSE(std::filesystem::exists(dir.file("open.msh")));
  CHECK(run(kTrocar + " mesh tet " + dir.file("absent.obj") + " --out " + dir.file("x.msh"), out) ==
        1);
  CHECK(contains(out, dir.file("absent.obj") + ": cannot open file"));
  CHECK(run(kTrocar + " mesh tet " + open + " --out " + dir.file("x.txt"), out) == 2);
  CHECK(contains(out, "--out must name a .msh file"));
}

TEST_CASE("cli: asset build names an unknown structure and a missing folder",
          "[assets][cli][bad]") {
  std::string out;
  CHECK(run(kTrocar + " asset build " + src("assets/anatomy/inguinal_right") + " --only spleen",
            out) == 1);
  CHECK(contains(out, "unknown structure 'spleen' (not in the label table)"));
  CHECK(run(kTrocar + " asset build /nonexistent-trocar-dir", out) == 1);
  CHECK(contains(out, "/nonexistent-trocar-dir: not a directory"));
  CHECK(run(kTrocar + " asset phantom --side middle --out x", out) == 2);
  CHECK(contains(out, "--side must be right or left, got 'middle'"));
}
