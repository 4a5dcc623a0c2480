# trocar_bench: benchmark cases, shared by `trocar bench ...` and the standalone bench binaries.
file(GLOB TROCAR_BENCH_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
if(TROCAR_BENCH_SOURCES)
  add_library(trocar_bench STATIC ${TROCAR_BENCH_SOURCES})
  target_include_directories(trocar_bench PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include
                                          PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
  target_link_libraries(trocar_bench PUBLIC trocar_engine)
  target_link_libraries(trocar_bench PRIVATE trocar::bullet)  # the btSoftBody peer of `bench accuracy`
  foreach(_lib trocar_meshio trocar_scripting trocar_metrics trocar_vtk)
    if(TARGET ${_lib})
      target_link_libraries(trocar_bench PUBLIC ${_lib})
    endif()
  endforeach()
  # Validation cases load the shipped meshes from the source tree (assets/meshes) wherever the
  # command runs from; $TROCAR_SOURCE_DIR in the environment overrides this at run time.
  target_compile_definitions(trocar_bench PRIVATE TROCAR_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  trocar_warnings(trocar_bench)
endif()
