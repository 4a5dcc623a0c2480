// Reading input files that a user or a damaged install may supply (scenarios, meshes, keyframe
// CSVs, device specs): the path must name a regular file (not a device, pipe or folder), the file
// must fit a size cap, and running out of memory is an error, never an abort.
//
// Limits (docs/security.md): scenario and library Lua files 4 MiB, keyframe CSVs 16 MiB, meshes
// 256 MiB, textures 32 MiB. A file that grows while it is read is cut at the cap and refused.
#pragma once

#include <cstddef>
#include <string>

#include "trocar/result.h"

namespace trocar {

inline constexpr std::size_t kMaxScriptBytes = std::size_t{4} << 20;   // Lua scenario/library files
inline constexpr std::size_t kMaxCsvBytes = std::size_t{16} << 20;     // keyframe CSVs
inline constexpr std::size_t kMaxMeshBytes = std::size_t{256} << 20;   // Gmsh / surface meshes
inline constexpr std::size_t kMaxTextureBytes = std::size_t{32} << 20;  // PNG textures (display only)

/// Checks that `path` is a regular file of at most `max_bytes` bytes. `what` names the input in
/// the message ("scenario file", "mesh"). Does not open the file.
Result<std::size_t> check_input_file(const std::string& path, std::size_t max_bytes, const char* what);

/// check_input_file() and then the whole file as bytes. Errors never quote the file's contents.
Result<std::string> read_input_file(const std::string& path, std::size_t max_bytes, const char* what);

/// "4 MiB" style size for messages.
std::string format_bytes(std::size_t bytes);

}  // namespace trocar
