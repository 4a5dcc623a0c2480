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

option(TROCAR_BUILD_TESTS "Build the Catch2 test suites" ON)
option(TROCAR_BUILD_VTK "Build the VTK viewer library (trocar_vtk)" ON)
option(TROCAR_WERROR "Treat warnings in Trocar code as errors" OFF)

include(cmake/TrocarWarnings.cmake)

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
include(cmake/TrocarDeps.cmake)
find_package(Threads REQUIRED)

add_subdirectory(engine)
add_subdirectory(scripting)
add_subdirectory(metrics)
add_subdirectory(bench)
add_subdirectory(apps)

if(TROCAR_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
