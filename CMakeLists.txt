cmake_minimum_required(VERSION 3.25)
# C is enabled as well as C++: Debian's VTK 9.1 config resolves its MPI target only with C on.
project(trocar VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

# ccache, when present, lets several build folders share compiled objects.
find_program(TROCAR_CCACHE ccache)
if(TROCAR_CCACHE)
  set(CMAKE_CXX_COMPILER_LAUNCHER ${TROCAR_CCACHE})
  set(CMAKE_C_COMPILER_LAUNCHER ${TROCAR_CCACHE})
endif()

# The layers above the engine, each with the one dependency it adds. The engine itself (with its
# param/, fem/ and mesh/ tooling) needs only Eigen and Bullet. An option that is ON needs its
# package; configure fails with the name of the option to turn off when the package is missing.
option(TROCAR_WITH_LUA "Scripting (Lua 5.4 scenarios) and, with SQLite, the session layer" ON)
option(TROCAR_WITH_SQLITE "The metrics store (SQLite) and, with Lua, the session layer" ON)
option(TROCAR_WITH_POSTGRESQL "With SQLite: the metrics store's PostgreSQL backend (libpq)" ON)
option(TROCAR_WITH_VTK "The viewer (VTK 9): snapshot, run --view, benchmark plots, asset pipeline" ON)
option(TROCAR_WITH_ASSIMP "Surface mesh import (OBJ, STL, PLY, glTF) through assimp" ON)
option(TROCAR_BUILD_TESTS "Build the Catch2 test suites" ON)
option(TROCAR_BUILD_APPS "Build the trocar command and the benchmarks" ON)
option(TROCAR_WERROR "Treat warnings in Trocar code as errors" OFF)

include(GNUInstallDirs)
include(cmake/TrocarWarnings.cmake)
include(cmake/TrocarLibrary.cmake)
include(cmake/TrocarDeps.cmake)   # every find_package, by option

add_subdirectory(engine)          # trocar_engine, trocar_param, trocar_fem, trocar_mesh
if(TROCAR_WITH_VTK)
  add_subdirectory(viewer)        # trocar_viewer
  add_subdirectory(tools/assets)  # trocar_assets (the anatomy asset pipeline)
endif()
if(TROCAR_WITH_LUA)
  add_subdirectory(scripting)     # trocar_scripting
endif()
if(TROCAR_WITH_SQLITE)
  add_subdirectory(metrics)       # trocar_metrics
endif()
if(TROCAR_WITH_LUA AND TROCAR_WITH_SQLITE)
  add_subdirectory(session)       # trocar_session (+ trocar_session_viewer with the viewer)
endif()
if(TROCAR_BUILD_APPS)
  add_subdirectory(bench)         # trocar_bench
  add_subdirectory(apps)          # the trocar command
endif()

include(cmake/TrocarHeaderCheck.cmake)  # every public header compiles on its own
include(cmake/TrocarInstall.cmake)  # cmake --install: headers, libraries, the Trocar package

if(TROCAR_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()

# one line per layer, so a build log shows what this configuration holds
get_property(_libs GLOBAL PROPERTY TROCAR_LIBRARIES)
message(STATUS "Trocar libraries: ${_libs}")
