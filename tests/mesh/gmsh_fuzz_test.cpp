// Robustness: mutated copies of valid .msh files (truncated, a line dropped, a token replaced)
// must load or fail with a message naming the file, never crash. Deterministic (fixed seed).
#include <catch2/catch.hpp>

#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "mesh_test_util.h"
#include "trocar/mesh_io.h"

using namespace trocar;
using namespace trocar::test;

namespace {

std::vector<std::string> read_lines(const std::string& path) {
  std::ifstream in(path);
  std::vector<std::string> lines;
  for (std::string l; std::getline(in, l);) lines.push_back(l);
  return lines;
}

void write_lines(const std::string& path, const std::vector<std::string>& lines) {
  std::ofstream out(path);
  for (const auto& l : lines) out << l << '\n';
}

}  // namespace

TEST_CASE("gmsh fuzz: mutated files load or fail cleanly", "[mesh][gmsh][errors]") {
  const std::filesystem::path dir = std::filesystem::path(TROCAR_BINARY_DIR) / "test-output" / "mesh";
  std::filesystem::create_directories(dir);
  const std::string out = (dir / "fuzz.msh").string();
  const char* garbage[] = {"", "x", "-1", "0", "nan", "1e400", "99999999999999999999", "4.0", "$Nodes",
                           "$EndElements", "1 2", "0.5"};
  std::mt19937 rng(20260101u);
  int loaded = 0, failed = 0;
  for (const char* source : {"one_tet.msh", "two_triangles.msh"}) {
    const std::vector<std::string> base = read_lines(bad_path(source));
    REQUIRE(base.size() > 10);
    for (int trial = 0; trial < 150; ++trial) {
      std::vector<std::string> lines = base;
      const auto pick = std::uniform_int_distribution<std::size_t>(0, lines.size() - 1)(rng);
      switch (trial % 3) {
        case 0: lines.resize(pick); break;                          // truncate
        case 1: lines.erase(lines.begin() + static_cast<long>(pick)); break;  // drop a line
        default: {                                                   // replace a token
          std::istringstream ss(lines[pick]);
          std::vector<std::string> tok;
          for (std::string t; ss >> t;) tok.push_back(t);
          const std::string g = garbage[std::uniform_int_distribution<std::size_t>(0, std::size(garbage) - 1)(rng)];
          if (tok.empty()) {
            lines[pick] = g;
          } else {
            tok[std::uniform_int_distribution<std::size_t>(0, tok.size() - 1)(rng)] = g;
            std::string joined;
            for (const auto& t : tok) joined += (joined.empty() ? "" : " ") + t;
            lines[pick] = joined;
          }
        }
      }
      write_lines(out, lines);
      auto r = load_gmsh(out);
      if (r.ok()) {
        ++loaded;
        CHECK((!r->tetrahedra.empty() || !r->triangles.empty()));
      } else {
        ++failed;
        CHECK_THAT(r.error().message(), Catch::Contains("fuzz.msh"));
      }
    }
  }
  INFO("loaded " << loaded << ", failed " << failed);
  CHECK(failed > 200);  // nearly every mutation breaks a file this small
}
