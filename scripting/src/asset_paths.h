// Confinement of asset paths that a scenario names (meshes, keyframe CSVs): docs/security.md.
#pragma once

#include <string>

#include "trocar/result.h"

namespace trocar::lua::detail {

/// Resolves `rel` (as written in the scenario) against `base` and checks that the file lies inside
/// one of the allowed folders: the scenario's own folder tree (`scenario_dir` and below) or the
/// data folder (`data_root`, set by --data DIR or found upwards). Absolute paths, '..' components,
/// NUL bytes and symbolic links that lead out are refused before anything is opened; the file must
/// be a regular file within `max_bytes`. `what` names the input ("mesh file"). The message never
/// quotes file contents. Returns the resolved path.
Result<std::string> resolve_asset_path(const std::string& rel, const std::string& base,
                                       const std::string& scenario_dir, const std::string& data_root,
                                       std::size_t max_bytes, const char* what);

}  // namespace trocar::lua::detail
