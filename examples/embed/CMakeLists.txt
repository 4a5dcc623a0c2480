# A host program built against an installed Trocar, the way an embedding simulator would:
#   cmake --install build --prefix /opt/trocar
#   cmake -S examples/embed -B build-embed -DCMAKE_PREFIX_PATH=/opt/trocar && cmake --build build-embed
#   build-embed/trocar_embed [SCENARIO.lua]
# CI does exactly this (tests/architecture/embed_package.cmake).
cmake_minimum_required(VERSION 3.25)
project(trocar_embed LANGUAGES C CXX)  # C: Debian's VTK config (pulled in with the viewer) wants it
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)

find_package(Trocar REQUIRED)
add_executable(trocar_embed main.cpp)
target_link_libraries(trocar_embed PRIVATE Trocar::engine Trocar::param Trocar::mesh)
if(TARGET Trocar::scripting)  # scenario files need the Lua layer
  target_link_libraries(trocar_embed PRIVATE Trocar::scripting)
  target_compile_definitions(trocar_embed PRIVATE EMBED_WITH_SCENARIOS=1)
endif()
