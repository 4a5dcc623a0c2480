# trocar_param: spring constants, preloads and masses from continuum mechanics (Wang 2005,
# Ch. 4-7: 1D beams, 2D plates, 3D solids, structured and unstructured meshes). Offline: run once
# when a tissue is built, never inside a step.
file(GLOB _sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
trocar_library(param SOURCES ${_sources})
target_link_libraries(trocar_param PUBLIC trocar_engine)
