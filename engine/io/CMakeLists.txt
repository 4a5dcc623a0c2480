# trocar_meshio: mesh file loaders (assimp for surfaces, our own Gmsh .msh v4 reader). Kept out of
# trocar_engine so that the engine itself links only Eigen and Bullet.
file(GLOB TROCAR_MESHIO_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
if(TROCAR_MESHIO_SOURCES)
  find_package(assimp REQUIRED)
  add_library(trocar_meshio STATIC ${TROCAR_MESHIO_SOURCES})
  target_include_directories(trocar_meshio PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
  target_link_libraries(trocar_meshio PUBLIC trocar_engine PRIVATE assimp::assimp)
  trocar_warnings(trocar_meshio)
endif()
