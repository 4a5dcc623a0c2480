// Finding the shipped assets (assets/meshes/*.msh, ...) from benchmarks and validation cases.
#pragma once

#include <string>

namespace trocar::bench {

/// Path of `relative` (e.g. "assets/meshes/plate_32x24.msh"): under $TROCAR_SOURCE_DIR if set,
/// else under the source tree the binary was built from, else searched in the working directory
/// and up to four parents. Returns `relative` unchanged if nothing exists (the loader then names it).
std::string asset_path(const std::string& relative);

}  // namespace trocar::bench
