# trocar_mesh: tissue meshes. Structured and unstructured builders, bandwidth reordering and the
# Gmsh .msh 4.1 reader need nothing but the engine; surface import (OBJ, STL, PLY, glTF) goes
# through assimp when TROCAR_WITH_ASSIMP is on, and otherwise load_surface_mesh() returns an error
# that says this build has no assimp.
set(_sources builders.cpp unstructured.cpp reorder.cpp gmsh_reader.cpp surface_check.cpp
             self_intersection.cpp)
list(TRANSFORM _sources PREPEND ${CMAKE_CURRENT_SOURCE_DIR}/src/)
if(TROCAR_WITH_ASSIMP)
  list(APPEND _sources ${CMAKE_CURRENT_SOURCE_DIR}/src/surface_loader_assimp.cpp)
else()
  list(APPEND _sources ${CMAKE_CURRENT_SOURCE_DIR}/src/surface_loader_none.cpp)
endif()
trocar_library(mesh SOURCES ${_sources})
target_link_libraries(trocar_mesh PUBLIC trocar_engine)
if(TROCAR_WITH_ASSIMP)
  target_link_libraries(trocar_mesh PRIVATE assimp::assimp)
endif()
