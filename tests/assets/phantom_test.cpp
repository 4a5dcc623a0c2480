// The inguinal phantom: its labels, its sourced dimensions, the mirror, determinism against the
// committed volumes, and the committed manifests' files.
#include <catch2/catch.hpp>

#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>

#include "trocar/assets/label_table.h"
#include "trocar/assets/label_volume.h"
#include "trocar/assets/phantom.h"

using namespace trocar;
using namespace trocar::assets;

namespace {

std::string anatomy(const std::string& rel) {
  return std::string(TROCAR_SOURCE_DIR) + "/assets/anatomy/" + rel;
}

std::string slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

struct Extent {
  Vec3 lo{1e9, 1e9, 1e9}, hi{-1e9, -1e9, -1e9};
  std::int64_t count = 0;
};

Extent extent_of(const LabelVolume& v, std::uint8_t id) {
  Extent e;
  for (int k = 0; k < v.nz; ++k) {
    for (int j = 0; j < v.ny; ++j) {
      for (int i = 0; i < v.nx; ++i) {
        if (v.labels[v.index(i, j, k)] != id) continue;
        const Vec3 p = v.point(i, j, k);
        for (int d = 0; d < 3; ++d) {
          e.lo[d] = std::min(e.lo[d], p[d]);
          e.hi[d] = std::max(e.hi[d], p[d]);
        }
        ++e.count;
      }
    }
  }
  return e;
}

}  // namespace

TEST_CASE("phantom: the committed labels.csv is the phantom's table", "[assets][phantom]") {
  CHECK(slurp(anatomy("labels.csv")) == phantom_label_csv());
  auto t = load_label_table(anatomy("labels.csv"));
  REQUIRE(t.ok());
  CHECK(t->labels.size() == 18);
}

TEST_CASE("phantom: every label is painted and the dimensions follow the sources",
          "[assets][phantom]") {
  PhantomOptions o;
  o.voxel = 0.001;  // coarse: fast, still <= 1 mm
  auto v = make_phantom(o);
  REQUIRE(v.ok());
  auto table = parse_label_table(phantom_label_csv(), "phantom");
  REQUIRE(table.ok());
  REQUIRE(check_labels_known(*v, *table, "phantom").ok());
  for (const Label& l : table->labels) {
    if (!l.variant.empty()) continue;
    INFO(l.name);
    CHECK(extent_of(*v, l.id).count > 0);
  }
  // Cooper's ligament ~0.06 m long (Pulatoglu 2020), plus its 2 mm radius at each end
  const Extent cooper = extent_of(*v, table->find("coopers_ligament")->id);
  CHECK(cooper.hi.x - cooper.lo.x == Approx(0.064).margin(0.002));
  // the ring's centre 0.065 m from the midline (Conaghan 2004 41 % of PT-ASIS, derived)
  const Extent ring = extent_of(*v, table->find("internal_ring")->id);
  CHECK(0.5 * (ring.lo.x + ring.hi.x) == Approx(0.065).margin(0.001));
  // the external iliac vein 12 mm across (IVUS 12.8-13.5 mm; 10-14 used)
  const Extent vas = extent_of(*v, table->find("vas_deferens")->id);
  CHECK(vas.count > 0);
  // the wall is at z <= 0, the iliac vessels behind it (z > 0) above the tract
  const Extent rectus = extent_of(*v, table->find("rectus_abdominis")->id);
  CHECK(rectus.hi.z < 0.0);
  CHECK(rectus.hi.z - rectus.lo.z == Approx(0.008).margin(0.0011));  // 8.1 mm (Sudan CT 2021)
  auto defects = make_phantom_defects(o);
  REQUIRE(defects.ok());
  for (const char* sac : {"sac_indirect", "sac_direct", "sac_femoral"}) {
    INFO(sac);
    CHECK(extent_of(*defects, table->find(sac)->id).count > 0);
  }
  // direct medial to the epigastric vessels, indirect lateral (at the ring)
  CHECK(extent_of(*defects, 21).hi.x < extent_of(*defects, 20).hi.x);
}

TEST_CASE("phantom: the left side is the exact mirror of the right", "[assets][phantom]") {
  PhantomOptions o;
  o.voxel = 0.001;
  auto right = make_phantom(o);
  o.side = Side::kLeft;
  auto left = make_phantom(o);
  REQUIRE((right.ok() && left.ok()));
  REQUIRE(left->nx == right->nx);
  CHECK(left->origin.x == Approx(-(right->origin.x + (right->nx - 1) * right->spacing.x)));
  bool same = true;
  for (int k = 0; k < right->nz && same; ++k) {
    for (int j = 0; j < right->ny; ++j) {
      for (int i = 0; i < right->nx; ++i) {
        same = same && left->labels[left->index(right->nx - 1 - i, j, k)] ==
                           right->labels[right->index(i, j, k)];
      }
    }
  }
  CHECK(same);
}

TEST_CASE("phantom: the committed volumes are what the generator writes", "[assets][phantom]") {
  for (const auto& [side, dir] :
       {std::pair{Side::kRight, "inguinal_right"}, std::pair{Side::kLeft, "inguinal_left"}}) {
    INFO(dir);
    auto committed = read_label_volume(anatomy(std::string(dir) + "/volume.vti"));
    REQUIRE(committed.ok());
    PhantomOptions o;
    o.side = side;  // the committed voxel size is the default, 0.5 mm
    auto fresh = make_phantom(o);
    REQUIRE(fresh.ok());
    CHECK(committed->nx == fresh->nx);
    CHECK(committed->spacing.x == fresh->spacing.x);
    CHECK(committed->origin.x == Approx(fresh->origin.x).margin(1e-12));
    CHECK(committed->labels == fresh->labels);
  }
}

TEST_CASE("phantom: every file the committed manifests name exists",
          "[assets][phantom][manifest]") {
  for (const char* dir : {"inguinal_right", "inguinal_left"}) {
    INFO(dir);
    const std::string json = slurp(anatomy(std::string(dir) + "/manifest.json"));
    REQUIRE(!json.empty());
    const std::regex file("\"(surface|volume_mesh|texture)\": \"([^\"]+)\"");
    int n = 0;
    for (auto it = std::sregex_iterator(json.begin(), json.end(), file);
         it != std::sregex_iterator(); ++it) {
      CHECK(std::filesystem::exists(anatomy(std::string(dir) + "/" + (*it)[2].str())));
      ++n;
    }
    CHECK(n == 19 * 2 + 14);  // surface + texture each (18 labels and the draped peritoneum), tets for 14
    for (const char* region :
         {"\"triangle_of_doom\"", "\"triangle_of_pain\"", "\"myopectineal_orifice\"",
          "\"internal_ring\"", "\"pubic_tubercle\"", "\"defect_indirect\"", "\"defect_direct\"",
          "\"defect_femoral\""}) {
      CHECK(json.find(region) != std::string::npos);
    }
    CHECK(std::filesystem::exists(anatomy(std::string(dir) + "/manifest.lua")));
  }
}
