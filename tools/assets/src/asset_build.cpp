// The asset pipeline driver (asset_build.h).
#include "trocar/assets/asset_build.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <set>

#include "regions.h"
#include "trocar/assets/peritoneum_drape.h"
#include "trocar/assets/gmsh_tet.h"
#include "trocar/assets/label_volume.h"
#include "trocar/assets/surface_extract.h"
#include "trocar/assets/textures.h"
#include "trocar/surface_check.h"

namespace trocar::assets {

namespace {

namespace fs = std::filesystem;

// tubes get cylindrical texture coordinates, sheets and solids planar ones
UvMapping mapping_for(const Label& l) {
  return (l.texture == "artery" || l.texture == "vein" || l.texture == "cord")
             ? UvMapping::kCylindrical
             : UvMapping::kPlanar;
}

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

// Extracts and checks one surface; a decimation that breaks closedness or makes the surface cross
// itself is retried with twice the triangles (at most three times).
Result<LabelSurface> checked_surface(const LabelVolume& v, const Label& l, const BuildOptions& o,
                                     const std::string& where, SurfaceReport* report) {
  ExtractOptions eo;
  eo.uv = mapping_for(l);
  eo.target_triangles = o.target_triangles;
  std::string problem;
  for (int attempt = 0; attempt < 4; ++attempt, eo.target_triangles *= 2) {
    auto s = extract_label_surface(v, l.id, eo, where);
    if (!s.ok()) return s.error();
    *report = check_surface(s->mesh);
    problem = solid_problem(*report);
    if (problem.empty()) return s;
  }
  return make_error(where, problem + " after extraction");
}

}  // namespace

Result<BuildReport> build_assets(const BuildOptions& o) {
  const auto t_all = std::chrono::steady_clock::now();
  std::error_code ec;
  if (!fs::is_directory(o.dir, ec)) return make_error(o.dir, "not a directory");
  if (o.target_triangles < 100 || o.target_triangles > 1'000'000) {
    return make_error(
        o.dir, "target triangles must be 100..1000000, got " + std::to_string(o.target_triangles));
  }
  std::string labels_path = o.labels;
  if (labels_path.empty()) {
    labels_path = (fs::path(o.dir) / "labels.csv").string();
    if (!fs::exists(labels_path, ec))
      labels_path = (fs::path(o.dir) / ".." / "labels.csv").lexically_normal().string();
  }
  auto table = load_label_table(labels_path);
  if (!table.ok()) return table.error();

  // the volumes: every .vti in DIR, in name order
  std::vector<std::string> volume_files;
  for (const auto& e : fs::directory_iterator(o.dir, ec)) {
    if (e.is_regular_file() && e.path().extension() == ".vti")
      volume_files.push_back(e.path().string());
  }
  std::sort(volume_files.begin(), volume_files.end());
  if (volume_files.empty()) return make_error(o.dir, "no label volume (.vti) in the folder");
  std::vector<LabelVolume> volumes;
  for (const std::string& f : volume_files) {
    auto v = read_label_volume(f);
    if (!v.ok()) return v.error();
    if (auto r = check_labels_known(*v, *table, f); !r) return r.error();
    volumes.push_back(std::move(v.value()));
  }
  for (const std::string& name : o.only) {
    if (table->find(name) == nullptr) {
      return make_error(labels_path,
                        "unknown structure '" + name.substr(0, 64) + "' (not in the label table)");
    }
  }

  // which labels each volume holds
  std::vector<std::pair<const Label*, std::size_t>> todo;  // label, volume index
  for (const Label& l : table->labels) {
    if (!o.only.empty() && std::find(o.only.begin(), o.only.end(), l.name) == o.only.end())
      continue;
    bool found = false;
    for (std::size_t vi = 0; vi < volumes.size() && !found; ++vi) {
      if (std::find(volumes[vi].labels.begin(), volumes[vi].labels.end(), l.id) !=
          volumes[vi].labels.end()) {
        todo.emplace_back(&l, vi);
        found = true;
      }
    }
    if (!found && !o.only.empty()) {
      return make_error(o.dir, "structure '" + l.name + "' (label " + std::to_string(l.id) +
                                   ") has no voxels in the volumes");
    }
    if (!found && o.progress) o.progress(l.name + ": no voxels, skipped");
  }

  const fs::path dir(o.dir);
  for (const char* sub : {"surfaces", "volumes", "textures"}) fs::create_directories(dir / sub, ec);
  BuildReport report;
  Doc structures = Doc::array();
  std::set<std::string> textures;
  int index = 0;
  for (const auto& [label, vi] : todo) {
    const Label& l = *label;
    const auto t0 = std::chrono::steady_clock::now();
    const std::string where = volume_files[vi] + ": " + l.name;
    SurfaceReport sr;
    auto surface = checked_surface(volumes[vi], l, o, where, &sr);
    if (!surface.ok()) return surface.error();
    const std::string obj = "surfaces/" + l.name + ".obj";
    if (auto r = write_obj(*surface, (dir / obj).string(), l.name); !r) return r.error();
    StructureReport s;
    s.name = l.name;
    s.label = l.id;
    s.kind = kind_name(l.kind);
    s.variant = l.variant;
    s.voxels = surface->voxels;
    s.voxel_volume = surface->voxel_volume;
    s.surface_volume = sr.volume;
    s.vertices = sr.vertices;
    s.triangles = sr.triangles;
    std::string msh;
    if (l.kind == LabelKind::kDeformable && o.tetrahedralize) {
      msh = "volumes/" + l.name + ".msh";
      TetOptions to;
      to.max_size = o.tet_size;
      to.gmsh = o.gmsh;
      auto tets = tetrahedralize(surface->mesh, (dir / msh).string(), to, where);
      if (!tets.ok()) return tets.error();
      s.tetrahedra = static_cast<std::int64_t>(tets->mesh.tetrahedra.size());
    }
    s.seconds = seconds_since(t0);
    textures.insert(l.texture);
    if (o.progress) {
      char line[256];
      std::snprintf(line, sizeof line,
                    "[%d/%zu] %-28s %9lld voxels -> %6lld triangles, volume %+5.2f %% of voxels, "
                    "%6lld tets, %6.2f s",
                    ++index, todo.size(), l.name.c_str(), static_cast<long long>(s.voxels),
                    static_cast<long long>(s.triangles),
                    100.0 * (s.surface_volume - s.voxel_volume) / s.voxel_volume,
                    static_cast<long long>(s.tetrahedra), s.seconds);
      o.progress(line);
    }
    structures.push(
        Doc::object()
            .set("name", Doc::string(l.name))
            .set("label", Doc::number(l.id))
            .set("kind", Doc::string(s.kind))
            .set("variant", l.variant.empty() ? Doc::null() : Doc::string(l.variant))
            .set("color", Doc::array()
                              .push(Doc::number(l.rgb[0] / 255.0))
                              .push(Doc::number(l.rgb[1] / 255.0))
                              .push(Doc::number(l.rgb[2] / 255.0)))
            .set("texture", Doc::string("textures/" + l.texture + ".png"))
            .set("surface", Doc::string(obj))
            .set("volume_mesh", msh.empty() ? Doc::null() : Doc::string(msh))
            .set("bbox", Doc::object().set("min", Doc::vec3(sr.lo)).set("max", Doc::vec3(sr.hi)))
            .set("voxels", Doc::number(static_cast<double>(s.voxels)))
            .set("voxel_volume", Doc::number(s.voxel_volume))
            .set("surface_volume", Doc::number(s.surface_volume))
            .set("vertices", Doc::number(static_cast<double>(s.vertices)))
            .set("triangles", Doc::number(static_cast<double>(s.triangles)))
            .set("tetrahedra", Doc::number(static_cast<double>(s.tetrahedra))));
    report.structures.push_back(s);
  }
  // the peritoneum: no label of its own, draped over everything the base volume holds
  Doc drape = Doc::null();
  if (o.peritoneum && o.only.empty()) {
    const auto t0 = std::chrono::steady_clock::now();
    std::size_t base = volumes.size();
    for (std::size_t i = 0; i < volume_files.size(); ++i)
      if (fs::path(volume_files[i]).filename() == "volume.vti") base = i;
    if (base == volumes.size()) return make_error(o.dir, "no volume.vti to drape the peritoneum over");
    auto sheet = drape_peritoneum(volumes[base], DrapeOptions{}, volume_files[base] + ": peritoneum");
    if (!sheet.ok()) return sheet.error();
    const std::string obj = "surfaces/peritoneum.obj";
    if (auto r = write_obj(*sheet, (dir / obj).string(), "peritoneum"); !r) return r.error();
    Vec3 lo{HUGE_VAL, HUGE_VAL, HUGE_VAL}, hi{-HUGE_VAL, -HUGE_VAL, -HUGE_VAL};
    for (const Vec3& p : sheet->mesh.nodes)
      for (int k = 0; k < 3; ++k) {
        lo[k] = std::min(lo[k], p[k]);
        hi[k] = std::max(hi[k], p[k]);
      }
    StructureReport s;
    s.name = "peritoneum";
    s.kind = "deformable";
    s.vertices = static_cast<std::int64_t>(sheet->mesh.nodes.size());
    s.triangles = static_cast<std::int64_t>(sheet->mesh.triangles.size());
    s.seconds = seconds_since(t0);
    textures.insert("peritoneum");
    if (o.progress) {
      char line[200];
      std::snprintf(line, sizeof line, "[drape] peritoneum: %lld nodes, %lld triangles (a sheet over the region), %6.2f s",
                    static_cast<long long>(s.vertices), static_cast<long long>(s.triangles), s.seconds);
      o.progress(line);
    }
    structures.push(Doc::object()
                        .set("name", Doc::string("peritoneum"))
                        .set("label", Doc::number(0))  // 0: derived (draped), not a label
                        .set("kind", Doc::string("deformable"))
                        .set("variant", Doc::null())
                        .set("color", Doc::array().push(Doc::number(0.93)).push(Doc::number(0.78)).push(Doc::number(0.74)))
                        .set("texture", Doc::string("textures/peritoneum.png"))
                        .set("surface", Doc::string(obj))
                        .set("sheet", Doc::boolean(true))  // an open 2D sheet, not a closed surface
                        .set("volume_mesh", Doc::null())
                        .set("bbox", Doc::object().set("min", Doc::vec3(lo)).set("max", Doc::vec3(hi)))
                        .set("voxels", Doc::number(0))
                        .set("voxel_volume", Doc::number(0))
                        .set("surface_volume", Doc::number(0))
                        .set("vertices", Doc::number(static_cast<double>(s.vertices)))
                        .set("triangles", Doc::number(static_cast<double>(s.triangles)))
                        .set("tetrahedra", Doc::number(0)));
    report.structures.push_back(s);
    // the sheet's rest heights on its grid, so that a scene can place tools on it (the landmark
    // drill's probe touches the peritoneum over each landmark): z at origin + (i, j) * spacing
    const DrapeOptions d;
    const Vec3& first = sheet->mesh.nodes.front();
    std::size_t nx = 1;
    while (nx < sheet->mesh.nodes.size() && sheet->mesh.nodes[nx].y == first.y) ++nx;
    Doc heights = Doc::array();
    for (const Vec3& p : sheet->mesh.nodes) heights.push(Doc::number(p.z));
    drape = Doc::object()
                .set("structure", Doc::string("peritoneum"))
                .set("origin", Doc::array().push(Doc::number(first.x)).push(Doc::number(first.y)))
                .set("spacing", Doc::number(d.spacing))
                .set("nx", Doc::number(static_cast<double>(nx)))
                .set("ny", Doc::number(static_cast<double>(sheet->mesh.nodes.size() / nx)))
                .set("z", std::move(heights));
  }
  for (const std::string& t : textures) {
    auto img = make_texture(t, o.texture_size);
    if (!img.ok()) return img.error();
    if (auto r = write_png(*img, (dir / "textures" / (t + ".png")).string()); !r) return r.error();
  }

  Doc regions = Doc::array();
  if (o.regions) {
    auto r = detail::derive_regions(volumes, *table);
    if (!r.ok()) return make_error(o.dir, r.error().message());
    regions = std::move(r.value());
  }
  double mean_x = 0.0;
  for (const LabelVolume& v : volumes) mean_x += v.origin.x + 0.5 * (v.nx - 1) * v.spacing.x;
  Doc files = Doc::array();
  for (const std::string& f : volume_files)
    files.push(Doc::string(fs::path(f).filename().string()));
  Doc defects = Doc::object();
  for (const Label& l : table->labels) {
    if (l.variant.empty()) continue;
    for (const StructureReport& s : report.structures) {
      if (s.name == l.name) {
        defects.set(l.variant, Doc::object()
                                   .set("structure", Doc::string(l.name))
                                   .set("region", Doc::string("defect_" + l.variant)));
      }
    }
  }
  report.manifest =
      Doc::object()
          .set("format", Doc::string("trocar-anatomy-1"))
          .set("name", Doc::string(fs::path(o.dir).lexically_normal().filename().string()))
          .set("side", Doc::string(mean_x >= 0.0 ? "right" : "left"))
          .set("units", Doc::string("m"))
          .set("frame",
               Doc::object()
                   .set("origin", Doc::string("midline, upper border of the pubic symphysis, on "
                                              "the plane of the transversalis fascia"))
                   .set("x", Doc::string(
                                 "patient's right (lateral on the right side, medial on the left)"))
                   .set("y", Doc::string("cranial (inferior to superior)"))
                   .set("z", Doc::string("from the abdominal wall into the abdomen, towards the "
                                         "laparoscope (anatomically posterior)")))
          .set("labels", Doc::string(fs::relative(labels_path, o.dir, ec).string()))
          .set("volumes", std::move(files))
          .set("structures", std::move(structures))
          .set("regions", std::move(regions))
          .set("defects", std::move(defects))
          .set("drape", std::move(drape));
  // a partial build (--only) updates its structures' files but leaves the folder's manifest
  // alone: it would otherwise list only the rebuilt structures
  if (o.only.empty()) {
    if (auto r = write_text_file((dir / "manifest.json").string(), report.manifest.to_json()); !r)
      return r.error();
    if (auto r = write_text_file((dir / "manifest.lua").string(), report.manifest.to_lua()); !r)
      return r.error();
  } else if (o.progress) {
    o.progress("partial build (--only): manifest.json and manifest.lua left unchanged");
  }
  report.seconds = seconds_since(t_all);
  return report;
}

}  // namespace trocar::assets
