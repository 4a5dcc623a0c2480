# trocar_assets: the offline anatomy asset tooling, above the engine. It generates the inguinal
# phantom (a labelled .vti volume), extracts each label's surface with VTK (flying edges,
# windowed sinc, quadric decimation), tetrahedralizes the deformable ones with Debian's gmsh
# command, writes procedural PNG textures and the manifest the scenarios read. Built with
# TROCAR_WITH_VTK; the engine and its tooling never include VTK.
file(GLOB _sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
trocar_library(assets SOURCES ${_sources})
target_link_libraries(trocar_assets PUBLIC trocar_mesh PRIVATE ${TROCAR_VTK_LIBRARIES})
