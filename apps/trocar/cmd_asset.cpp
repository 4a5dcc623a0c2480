// trocar asset phantom --side right|left --out DIR [--voxel M] [--labels FILE]: the inguinal
//   phantom's label volumes (DIR/volume.vti: normal anatomy; DIR/defects.vti: the hernia sacs).
// trocar asset build DIR [...]: the asset pipeline on DIR's volumes (surfaces, tet volumes,
//   textures, regions, manifest); one progress line per structure with its time.
// Formats and frame: docs/anatomy.md. Exit 0 ok, 1 bad input or a failed step, 2 usage.
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <sstream>
#include <string>
#include <vector>

#include "args.h"
#include "command.h"
#include "json_text.h"
#include "trocar/assets/asset_build.h"
#include "trocar/assets/manifest.h"
#include "trocar/assets/phantom.h"

namespace trocar::app {
namespace {

namespace fs = std::filesystem;

int fail(const std::string& what, const Error& e) {
  std::fprintf(stderr, "trocar asset %s: %s\n", what.c_str(), e.message().c_str());
  return kExitFailure;
}

int run_phantom(const std::vector<std::string>& argv) {
  Args args("asset phantom", {"--help"}, {"--side", "--out", "--voxel", "--labels"});
  if (!args.parse(argv)) return usage_error("asset phantom", args.error());
  if (!args.positional().empty())
    return usage_error("asset phantom", "unexpected argument '" + args.positional()[0] + "'");
  assets::PhantomOptions o;
  const std::string side = args.get_or("--side", "right");
  if (side == "right") {
    o.side = assets::Side::kRight;
  } else if (side == "left") {
    o.side = assets::Side::kLeft;
  } else {
    return usage_error("asset phantom", "--side must be right or left, got '" + side + "'");
  }
  if (!args.get_double("--voxel", 0.0005, &o.voxel))
    return usage_error("asset phantom", args.error());
  if (!(o.voxel >= 0.0002 && o.voxel <= 0.001)) {
    return usage_error("asset phantom", "--voxel must be 0.0002..0.001 (m)");
  }
  const auto out = args.get("--out");
  if (!out) return usage_error("asset phantom", "--out DIR is required");
  std::error_code ec;
  const fs::path dir(*out);
  if (!fs::is_directory(dir, ec)) {
    const fs::path parent = dir.has_parent_path() ? dir.parent_path() : fs::path(".");
    if (!fs::is_directory(parent, ec))
      return usage_error("asset phantom", "no folder " + parent.string());
    fs::create_directory(dir, ec);
    if (ec) return fail("phantom", make_error(*out, "cannot create the folder"));
  }
  auto base = assets::make_phantom(o);
  if (!base.ok()) return fail("phantom", base.error());
  auto defects = assets::make_phantom_defects(o);
  if (!defects.ok()) return fail("phantom", defects.error());
  for (const auto& [name, vol] :
       {std::pair{"volume.vti", &base.value()}, std::pair{"defects.vti", &defects.value()}}) {
    const std::string path = (dir / name).string();
    if (auto r = assets::write_label_volume(*vol, path); !r) return fail("phantom", r.error());
    std::printf("%s: %d x %d x %d voxels of %.4g m\n", path.c_str(), vol->nx, vol->ny, vol->nz,
                o.voxel);
  }
  if (const auto labels = args.get("--labels")) {
    if (auto r = assets::write_text_file(*labels, assets::phantom_label_csv()); !r)
      return fail("phantom", r.error());
  }
  return kExitOk;
}

std::vector<std::string> split_names(const std::string& s) {
  std::vector<std::string> out;
  std::stringstream in(s);
  std::string item;
  while (std::getline(in, item, ',')) {
    if (!item.empty()) out.push_back(item);
  }
  return out;
}

int run_build(const std::vector<std::string>& argv) {
  Args args("asset build", {"--help", "--no-tet", "--no-regions", "--json"},
            {"--labels", "--only", "--triangles", "--tet-size", "--texture-size"});
  if (!args.parse(argv)) return usage_error("asset build", args.error());
  if (args.positional().size() != 1) return usage_error("asset build", "expected one DIR");
  assets::BuildOptions o;
  o.dir = args.positional()[0];
  o.labels = args.get_or("--labels", "");
  if (const auto only = args.get("--only")) o.only = split_names(*only);
  long triangles = 1000, texture = 128;
  if (!args.get_int("--triangles", 1000, &triangles) ||
      !args.get_int("--texture-size", 128, &texture) ||
      !args.get_double("--tet-size", 0.0, &o.tet_size)) {
    return usage_error("asset build", args.error());
  }
  if (triangles < 100 || triangles > 1000000)
    return usage_error("asset build", "--triangles must be 100..1000000");
  if (texture < 16 || texture > 1024)
    return usage_error("asset build", "--texture-size must be 16..1024");
  if (!(o.tet_size >= 0.0) || !std::isfinite(o.tet_size) || o.tet_size > 0.05) {
    return usage_error("asset build", "--tet-size must be 0..0.05 (m)");
  }
  o.target_triangles = triangles;
  o.texture_size = static_cast<int>(texture);
  o.tetrahedralize = !args.has("--no-tet");
  o.regions = !args.has("--no-regions");
  o.progress = [](const std::string& line) {
    std::fprintf(stderr, "%s\n", line.c_str());
    std::fflush(stderr);
  };
  auto r = assets::build_assets(o);
  if (!r.ok()) return fail("build", r.error());
  if (args.has("--json")) {
    std::printf("[\n");
    for (std::size_t i = 0; i < r->structures.size(); ++i) {
      const auto& s = r->structures[i];
      std::printf(
          "  {\"name\": \"%s\", \"label\": %d, \"kind\": \"%s\", \"voxels\": %lld, "
          "\"voxel_volume\": %s, "
          "\"surface_volume\": %s, \"triangles\": %lld, \"tetrahedra\": %lld, \"seconds\": %s}%s\n",
          json_escape(s.name).c_str(), s.label, s.kind.c_str(), static_cast<long long>(s.voxels),
          json_number(s.voxel_volume).c_str(), json_number(s.surface_volume).c_str(),
          static_cast<long long>(s.triangles), static_cast<long long>(s.tetrahedra),
          json_number(s.seconds).c_str(), i + 1 < r->structures.size() ? "," : "");
    }
    std::printf("]\n");
  } else {
    std::printf("%s: %zu structures in %.1f s%s\n", o.dir.c_str(), r->structures.size(), r->seconds,
                o.only.empty() ? "; manifest.json and manifest.lua written" : "");
  }
  return kExitOk;
}

int run_asset(const std::vector<std::string>& argv) {
  if (argv.empty()) return usage_error("asset", "expected a subcommand (phantom or build)");
  const std::vector<std::string> rest(argv.begin() + 1, argv.end());
  if (argv[0] == "phantom") return run_phantom(rest);
  if (argv[0] == "build") return run_build(rest);
  return usage_error("asset", "unknown subcommand '" + argv[0] + "' (phantom or build)");
}

CommandRegistration reg{
    "asset", "generate the inguinal phantom, build anatomy assets from label volumes",
    "usage: trocar asset phantom --side right|left --out DIR [--voxel M] [--labels FILE]\n"
    "         writes DIR/volume.vti (normal anatomy) and DIR/defects.vti (hernia sacs); voxel in "
    "m\n"
    "         (default 0.0005); --labels also writes the phantom's label table\n"
    "       trocar asset build DIR [--labels FILE] [--only NAME,...] [--triangles N] [--tet-size "
    "M]\n"
    "                              [--texture-size PX] [--no-tet] [--no-regions] [--json]\n"
    "         surfaces/*.obj, volumes/*.msh (deformable), textures/*.png, manifest.json/.lua;\n"
    "         labels default DIR/labels.csv, else DIR/../labels.csv (docs/anatomy.md)",
    &run_asset};

}  // namespace
}  // namespace trocar::app
