// trocar mesh info FILE [--json] [--scale S]: what a surface (any format assimp reads: OBJ, STL,
// PLY, glTF, ...) or a Gmsh .msh volume holds: vertices, triangles, tetrahedra, bounding box,
// closed or not, self-intersections, enclosed volume and a guess of its length unit.
// trocar mesh tet SURFACE --out FILE.msh: see cmd_mesh_tet.cpp (builds with the asset tooling).
// Exit 0 ok, 1 the file cannot be read (the message names it), 2 usage.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include "args.h"
#include "command.h"
#include "json_text.h"
#include "mesh_command.h"
#include "trocar/mesh_io.h"
#include "trocar/surface_check.h"

namespace trocar::app {

MeshTetFn& mesh_tet() {
  static MeshTetFn fn = nullptr;
  return fn;
}

bool is_gmsh_file(const std::string& path) {
  return std::filesystem::path(path).extension() == ".msh";
}

Result<LoadedMesh> load_any_mesh(const std::string& path, double scale) {
  LoadedMesh m;
  if (is_gmsh_file(path)) {
    auto v = load_gmsh(path, scale);
    if (!v.ok()) return v.error();
    m.surface.nodes = v->nodes;
    m.surface.triangles = v->triangles;
    m.tetrahedra = static_cast<std::int64_t>(v->tetrahedra.size());
    m.volume_file = true;
    return m;
  }
  auto s = load_surface_mesh(path, scale);
  if (!s.ok()) return s.error();
  m.surface = std::move(s.value());
  return m;
}

std::string unit_warning(const std::string& path, const SurfaceReport& r) {
  if (r.units == UnitGuess::kMetres) return {};
  const double extent = std::max({r.hi.x - r.lo.x, r.hi.y - r.lo.y, r.hi.z - r.lo.z});
  char buf[320];
  std::snprintf(buf, sizeof buf,
                "%s: warning: the mesh is %.4g across, too large for metres (guessed unit: %s); "
                "Trocar expects metres, pass --scale %s",
                path.c_str(), extent, unit_name(r.units),
                r.units == UnitGuess::kMillimetres ? "0.001" : "S");
  return buf;
}

namespace {

int run_info(const std::vector<std::string>& argv) {
  Args args("mesh info", {"--json", "--help"}, {"--scale"});
  if (!args.parse(argv)) return usage_error("mesh info", args.error());
  double scale = 1.0;
  if (!args.get_double("--scale", 1.0, &scale)) return usage_error("mesh info", args.error());
  if (!(scale > 0.0) || !std::isfinite(scale))
    return usage_error("mesh info", "--scale must be > 0");
  if (args.positional().size() != 1) return usage_error("mesh info", "expected one FILE");
  const std::string path = args.positional()[0];
  auto m = load_any_mesh(path, scale);
  if (!m.ok()) {
    std::fprintf(stderr, "trocar mesh info: %s\n", m.error().message().c_str());
    return kExitFailure;
  }
  const SurfaceReport r = check_surface(m->surface);
  if (const std::string w = unit_warning(path, r); !w.empty())
    std::fprintf(stderr, "%s\n", w.c_str());
  if (args.has("--json")) {
    std::printf(
        "{\"file\": \"%s\", \"kind\": \"%s\", \"vertices\": %lld, \"triangles\": %lld, "
        "\"tetrahedra\": %lld, \"bbox\": {\"min\": [%s, %s, %s], \"max\": [%s, %s, %s]}, "
        "\"closed\": %s, \"boundary_edges\": %lld, \"nonmanifold_edges\": %lld, "
        "\"oriented\": %s, \"self_intersections\": %lld, \"volume\": %s, \"area\": %s, "
        "\"units_guess\": \"%s\", \"scale\": %s}\n",
        json_escape(path).c_str(), m->volume_file ? "volume" : "surface",
        static_cast<long long>(r.vertices), static_cast<long long>(r.triangles),
        static_cast<long long>(m->tetrahedra), json_number(r.lo.x).c_str(),
        json_number(r.lo.y).c_str(), json_number(r.lo.z).c_str(), json_number(r.hi.x).c_str(),
        json_number(r.hi.y).c_str(), json_number(r.hi.z).c_str(), r.closed ? "true" : "false",
        static_cast<long long>(r.boundary_edges), static_cast<long long>(r.nonmanifold_edges),
        r.oriented ? "true" : "false", static_cast<long long>(r.self_intersections),
        r.closed ? json_number(r.volume).c_str() : "null", json_number(r.area).c_str(),
        unit_name(r.units), json_number(scale).c_str());
    return kExitOk;
  }
  std::printf("%s: %s\n", path.c_str(), m->volume_file ? "Gmsh volume" : "surface");
  std::printf("  vertices %lld, triangles %lld, tetrahedra %lld\n",
              static_cast<long long>(r.vertices), static_cast<long long>(r.triangles),
              static_cast<long long>(m->tetrahedra));
  std::printf("  bounding box [%.6g, %.6g, %.6g] .. [%.6g, %.6g, %.6g]\n", r.lo.x, r.lo.y, r.lo.z,
              r.hi.x, r.hi.y, r.hi.z);
  std::printf(
      "  closed %s (%lld boundary, %lld non-manifold edges), oriented %s, self-intersections "
      "%lld\n",
      r.closed ? "yes" : "no", static_cast<long long>(r.boundary_edges),
      static_cast<long long>(r.nonmanifold_edges), r.oriented ? "yes" : "no",
      static_cast<long long>(r.self_intersections));
  if (r.closed) std::printf("  enclosed volume %.6g, area %.6g\n", r.volume, r.area);
  std::printf("  units guess: %s\n", unit_name(r.units));
  return kExitOk;
}

int run_mesh(const std::vector<std::string>& argv) {
  if (argv.empty() || argv[0] == "--help" || argv[0] == "-h") {
    std::printf(
        "usage: trocar mesh info FILE [--json] [--scale S]\n"
        "       trocar mesh tet SURFACE --out FILE.msh [--scale S] [--size M]\n");
    return argv.empty() ? kExitUsage : kExitOk;
  }
  const std::vector<std::string> rest(argv.begin() + 1, argv.end());
  if (argv[0] == "info") return run_info(rest);
  if (argv[0] == "tet") {
    if (mesh_tet() == nullptr) {
      return usage_error("mesh tet",
                         "tetrahedralization is part of the asset tooling, which this "
                         "build has not (configure with TROCAR_WITH_VTK=ON)");
    }
    return mesh_tet()(rest);
  }
  return usage_error("mesh", "unknown subcommand '" + argv[0] + "' (info or tet)");
}

CommandRegistration reg{
    "mesh", "inspect a surface or Gmsh volume, tetrahedralize a surface",
    "usage: trocar mesh info FILE [--json] [--scale S]\n"
    "       trocar mesh tet SURFACE --out FILE.msh [--scale S] [--size M]\n"
    "  info  vertices, triangles, tetrahedra, bounding box, closed, units guess\n"
    "  tet   tetrahedralize a closed surface with gmsh (asset tooling builds)",
    &run_mesh};

}  // namespace
}  // namespace trocar::app
