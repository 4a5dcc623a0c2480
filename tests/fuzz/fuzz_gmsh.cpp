// Fuzz target: the Gmsh .msh 4.1 decoder (engine/mesh/src/gmsh_reader.cpp) on text in memory and,
// for meshes it accepts, the element indices it returns.
#include <cstddef>
#include <cstdint>
#include <string>

#include "trocar/mesh_io.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  auto mesh = trocar::parse_gmsh(text, "fuzz.msh");
  if (!mesh.ok()) return 0;
  const auto n = static_cast<std::int32_t>(mesh->nodes.size());
  for (const auto& t : mesh->tetrahedra)
    for (std::int32_t v : t.v)
      if (v < 0 || v >= n) __builtin_trap();
  for (const auto& t : mesh->triangles)
    for (std::int32_t v : t.v)
      if (v < 0 || v >= n) __builtin_trap();
  return 0;
}
