# trocar_bench: benchmarks, validation cases and the stress catalogue, shared by `trocar bench`,
# `trocar validate`, `trocar stress` and the tests that check their rows. It needs the engine and
# its offline tooling; with the viewer it also draws the accuracy plots (TROCAR_BENCH_PLOTS).
file(GLOB _sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(trocar_bench STATIC ${_sources})
target_include_directories(trocar_bench PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include
                                        PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(trocar_bench PUBLIC trocar_engine trocar_param trocar_fem trocar_mesh
                                   PRIVATE trocar::bullet)  # the btSoftBody peer of `bench accuracy`
if(TARGET trocar_viewer)
  target_link_libraries(trocar_bench PRIVATE trocar_viewer)
  target_compile_definitions(trocar_bench PRIVATE TROCAR_BENCH_PLOTS=1)
else()
  target_compile_definitions(trocar_bench PRIVATE TROCAR_BENCH_PLOTS=0)
endif()
# Validation cases load the shipped meshes from the source tree (assets/meshes) wherever the
# command runs from; $TROCAR_SOURCE_DIR in the environment overrides this at run time.
target_compile_definitions(trocar_bench PRIVATE TROCAR_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
trocar_warnings(trocar_bench)
