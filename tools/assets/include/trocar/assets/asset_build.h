// `trocar asset build DIR`: every labelled structure of DIR's volumes to a surface (OBJ with
// texture coordinates), a tetrahedral volume for the deformable ones (Gmsh .msh 4.1), the
// procedural textures (PNG), the named regions derived from the anatomy, and the manifest
// (manifest.json and manifest.lua) that lists them. Layout and formats: docs/anatomy.md.
#pragma once

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "trocar/assets/manifest.h"
#include "trocar/result.h"

namespace trocar::assets {

struct BuildOptions {
  std::string dir;                // holds volume.vti (and defects.vti); outputs go here
  std::string labels;             // label table; empty: DIR/labels.csv, else DIR/../labels.csv
  std::vector<std::string> only;  // build just these structures (names); empty: all
  std::int64_t target_triangles = 1000;  // per structure (keeps the committed assets small)
  double tet_size = 0.0;                 // m, 0: from the surface
  bool tetrahedralize = true;
  bool regions = true;  // derive the named regions (needs the phantom's labels)
  /// drape the peritoneum over volume.vti (surfaces/peritoneum.obj, a deformable sheet; full
  /// builds only: --only leaves it alone)
  bool peritoneum = true;
  std::string gmsh = "gmsh";
  int texture_size = 128;                            // pixels
  std::function<void(const std::string&)> progress;  // one line per structure
};

struct StructureReport {
  std::string name;
  int label = 0;
  std::string kind, variant;
  std::int64_t voxels = 0;
  double voxel_volume = 0.0;    // m^3
  double surface_volume = 0.0;  // m^3
  std::int64_t vertices = 0, triangles = 0, tetrahedra = 0;
  double seconds = 0.0;  // wall time of this structure
};

struct BuildReport {
  std::vector<StructureReport> structures;
  Doc manifest;
  double seconds = 0.0;
};

Result<BuildReport> build_assets(const BuildOptions& options);

}  // namespace trocar::assets
