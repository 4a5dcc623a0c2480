// trocar mesh tet SURFACE --out FILE.msh [--scale S] [--size M]: a closed surface (any format
// assimp reads, or a .msh's boundary) tetrahedralized with gmsh into a Gmsh 4.1 volume. An open,
// non-manifold or self-intersecting surface is refused with the reason. Exit 0 ok, 1 refused or
// failed, 2 usage.
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include "args.h"
#include "command.h"
#include "mesh_command.h"
#include "trocar/assets/gmsh_tet.h"

namespace trocar::app {
namespace {

int run_tet(const std::vector<std::string>& argv) {
  Args args("mesh tet", {"--help"}, {"--out", "--scale", "--size"});
  if (!args.parse(argv)) return usage_error("mesh tet", args.error());
  double scale = 1.0, size = 0.0;
  if (!args.get_double("--scale", 1.0, &scale) || !args.get_double("--size", 0.0, &size)) {
    return usage_error("mesh tet", args.error());
  }
  if (!(scale > 0.0) || !std::isfinite(scale))
    return usage_error("mesh tet", "--scale must be > 0");
  if (!(size >= 0.0) || !std::isfinite(size))
    return usage_error("mesh tet", "--size must be >= 0 (m)");
  if (args.positional().size() != 1) return usage_error("mesh tet", "expected one SURFACE file");
  const auto out = args.get("--out");
  if (!out) return usage_error("mesh tet", "--out FILE.msh is required");
  // the output: a .msh file in an existing folder, never over something that is not a file
  namespace fs = std::filesystem;
  std::error_code ec;
  const fs::path out_path(*out);
  if (out_path.extension() != ".msh") return usage_error("mesh tet", "--out must name a .msh file");
  const fs::path parent = out_path.has_parent_path() ? out_path.parent_path() : fs::path(".");
  if (!fs::is_directory(parent, ec)) return usage_error("mesh tet", "no folder " + parent.string());
  if (fs::exists(out_path, ec) && !fs::is_regular_file(out_path, ec)) {
    return usage_error("mesh tet", *out + " exists and is not a regular file");
  }
  const std::string path = args.positional()[0];
  auto m = load_any_mesh(path, scale);
  if (!m.ok()) {
    std::fprintf(stderr, "trocar mesh tet: %s\n", m.error().message().c_str());
    return kExitFailure;
  }
  const SurfaceReport r = check_surface(m->surface);
  if (const std::string w = unit_warning(path, r); !w.empty())
    std::fprintf(stderr, "%s\n", w.c_str());
  assets::TetOptions options;
  options.max_size = size;
  auto tets = assets::tetrahedralize(m->surface, *out, options, path);
  if (!tets.ok()) {
    std::fprintf(stderr, "trocar mesh tet: %s\n", tets.error().message().c_str());
    return kExitFailure;
  }
  std::printf("%s: %zu nodes, %zu tetrahedra, volume %.6g (surface encloses %.6g)\n", out->c_str(),
              tets->mesh.nodes.size(), tets->mesh.tetrahedra.size(), tets->volume, r.volume);
  return kExitOk;
}

struct Install {
  Install() { mesh_tet() = &run_tet; }
} install;

}  // namespace
}  // namespace trocar::app
