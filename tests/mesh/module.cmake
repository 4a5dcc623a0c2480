# tests/mesh: without assimp (TROCAR_WITH_ASSIMP=OFF) the surface-import tests cannot load their
# files; they are replaced by the check that load_surface_mesh() then says why it cannot.
if(NOT TROCAR_WITH_ASSIMP)
  get_target_property(_mesh_sources ${_target} SOURCES)
  list(FILTER _mesh_sources EXCLUDE REGEX "surface_loader_test\\.cpp$")
  list(APPEND _mesh_sources ${_dir}/surface_loader_without_assimp.cpp)
  set_property(TARGET ${_target} PROPERTY SOURCES ${_mesh_sources})
endif()
