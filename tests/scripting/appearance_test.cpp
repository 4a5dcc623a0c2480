// A tissue's display keys (texture, texture_scale, opacity, specular): the texture is confined like
// a mesh path and its PNG structure is checked at load, so `trocar check` names a bad file; a mesh
// file's texture coordinates are used.
#include <catch2/catch.hpp>

#include <array>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

#include <unistd.h>

#include "scenario_test_util.h"
#include "trocar/world.h"

using namespace trocar;
using namespace trocar::lua;
namespace fs = std::filesystem;

namespace {

const std::string kTexture = "tests/data/textures/fibres_128.png";  // relative to the data folder

std::string scene(
    const std::string& keys,
    const std::string& geometry = "cubic = { nx = 3, ny = 3, nz = 2, spacing = 0.01 }") {
  return "scenario { name = \"look\" }\n"
         "tissue \"wall\" { material = \"abdominal-wall\", model = \"wang-ch7\", " +
         geometry + keys + " }\n" +
         "step \"s\" { instruction = \"i\", done = function() return true end }\n";
}

std::string read_bytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

std::uint32_t crc32(const std::string& s) {
  std::uint32_t c = 0xFFFFFFFFu;
  for (unsigned char b : s) {
    c ^= b;
    for (int k = 0; k < 8; ++k) c = (c & 1u) ? 0xEDB88320u ^ (c >> 1) : c >> 1;
  }
  return c ^ 0xFFFFFFFFu;
}

void put_be32(std::string& s, std::size_t at, std::uint32_t v) {
  for (int k = 0; k < 4; ++k) s[at + k] = static_cast<char>((v >> (24 - 8 * k)) & 0xFFu);
}

/// The texture with its IHDR width, height and bit depth replaced and the CRC made right again.
std::string with_header(std::string png, std::uint32_t w, std::uint32_t h, int depth) {
  put_be32(png, 16, w);
  put_be32(png, 20, h);
  png[24] = static_cast<char>(depth);
  put_be32(png, 29, crc32(png.substr(12, 17)));
  return png;
}

/// A folder under the source tree (the data folder), removed at the end.
struct Scratch {
  fs::path dir;
  std::string rel;  // relative to the data folder
  Scratch() {
    std::string tmpl = std::string(TROCAR_SOURCE_DIR) + "/tests/data/textures/tmp-XXXXXX";
    if (char* p = ::mkdtemp(tmpl.data())) dir = p;
    rel = fs::relative(dir, TROCAR_SOURCE_DIR).generic_string();
  }
  ~Scratch() {
    std::error_code ec;
    fs::remove_all(dir, ec);
  }
  std::string write(const std::string& name, const std::string& bytes) const {
    std::ofstream(dir / name, std::ios::binary) << bytes;
    return rel + "/" + name;
  }
};

std::string problems_with_texture(const std::string& rel) {
  return test::all_problems(test::load(scene(", texture = \"" + rel + "\"")));
}

}  // namespace

TEST_CASE("appearance keys load into the tissue's appearance", "[lua][appearance]") {
  const LoadResult r = test::load(scene(
      ", texture = \"" + kTexture + "\", texture_scale = 0.02, opacity = 0.55, specular = 0.8"));
  INFO(test::all_problems(r));
  REQUIRE(r.ok());
  const TissueAppearance& a = r.scenario->world.tissues.at(0).appearance;
  CHECK(a.texture.size() > kTexture.size());
  CHECK(a.texture.substr(a.texture.size() - kTexture.size()) == kTexture);
  CHECK(a.texture_scale == 0.02);
  CHECK(a.opacity == 0.55);
  CHECK(a.specular == 0.8);
  CHECK(a.uv.empty());  // a lattice: the world projects its rest shape
  // defaults
  const LoadResult d = test::load(scene(""));
  REQUIRE(d.ok());
  const TissueAppearance& b = d.scenario->world.tissues.at(0).appearance;
  CHECK(b.texture.empty());
  CHECK(b.opacity == 1.0);
  CHECK(b.specular == 0.5);
  CHECK(b.texture_scale == 0.03);
}

TEST_CASE("appearance: a mesh file's texture coordinates reach the snapshot", "[lua][appearance]") {
  const LoadResult r = test::load(
      "scenario { name = \"uv\" }\n"
      "tissue \"sheet\" { material = \"peritoneum\", model = \"wang-ch6\", "
      "mesh = \"tests/data/meshes/textured_square.obj\", texture = \"" +
      kTexture +
      "\" }\n"
      "step \"s\" { instruction = \"i\", done = function() return true end }\n");
  INFO(test::all_problems(r));
  REQUIRE(r.ok());
  const std::vector<float>& uv = r.scenario->world.tissues.at(0).appearance.uv;
  REQUIRE(uv.size() == 8);
  auto w = create_world(r.scenario->world);
  REQUIRE(w.ok());
  RenderSnapshot s;
  w->fill_render_snapshot(s);
  const TissueSnapshot& t = s.tissues.at(0);
  REQUIRE(t.appearance.uv == uv);
  for (std::size_t i = 0; i < t.pos.size(); ++i)
    CHECK(uv[2 * i] == Approx(t.pos[i].x / 0.01).margin(1e-6));
}

TEST_CASE("appearance: texture paths are confined and bad PNGs are load errors naming the file",
          "[lua][appearance][robust]") {
  CHECK(test::contains(problems_with_texture("/etc/passwd"), "absolute path"));
  CHECK(test::contains(problems_with_texture("../../../../etc/passwd"), "'..'"));
  CHECK(test::contains(
      problems_with_texture("tests/data/textures/missing.png"),
      "t.lua:2: tissue 'wall': texture file 'tests/data/textures/missing.png' not found"));
  Scratch s;
  REQUIRE_FALSE(s.dir.empty());
  const std::string good = read_bytes(std::string(TROCAR_SOURCE_DIR) + "/" + kTexture);
  REQUIRE(good.size() > 100);
  struct Case {
    std::string name, bytes, says;
  };
  std::string flipped = good;
  flipped[good.size() / 2] = static_cast<char>(flipped[good.size() / 2] ^ 0x40);
  const std::vector<Case> cases = {
      {"text.png", "this is not an image\n", "not a PNG file (no PNG signature)"},
      {"empty.png", "", "not a PNG file"},
      {"truncated.png", good.substr(0, good.size() / 2), "truncated PNG"},
      {"flipped.png", flipped, "fails its CRC check"},
      {"huge.png", with_header(good, 5000, 128, 8),
       "texture is 5000 x 128 pixels; at most 4096 x 4096"},
      {"deep.png", with_header(good, 128, 128, 16), "16 bits per sample; 8 are accepted"},
      {"no_end.png", good.substr(0, good.size() - 12), "truncated PNG"},
  };
  for (const Case& c : cases) {
    INFO(c.name);
    const std::string rel = s.write(c.name, c.bytes);
    const std::string p = problems_with_texture(rel);
    INFO(p);
    CHECK(test::contains(p, "t.lua:2: tissue 'wall': texture: "));
    CHECK(test::contains(p, rel));
    CHECK(test::contains(p, c.says));
  }
  // the untouched copy loads
  const std::string rel = s.write("copy.png", good);
  CHECK(problems_with_texture(rel).empty());
}
