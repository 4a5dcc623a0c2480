# One Catch2 (v2, Debian's catch2) executable per folder under tests/: tests/<module>/*_test.cpp
# builds test_<module>, and every TEST_CASE is registered with CTest.
find_package(Catch2 REQUIRED)
include(Catch)

add_library(trocar_test_main STATIC ${CMAKE_CURRENT_SOURCE_DIR}/support/test_main.cpp)
target_link_libraries(trocar_test_main PUBLIC Catch2::Catch2)
target_include_directories(trocar_test_main PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/support)
target_compile_definitions(trocar_test_main PUBLIC
  TROCAR_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  TROCAR_BINARY_DIR="${PROJECT_BINARY_DIR}")

file(GLOB TROCAR_TEST_DIRS LIST_DIRECTORIES true CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*)
foreach(_dir ${TROCAR_TEST_DIRS})
  get_filename_component(_module ${_dir} NAME)
  if(NOT IS_DIRECTORY ${_dir} OR _module STREQUAL "support" OR _module STREQUAL "data")
    continue()
  endif()
  file(GLOB _sources CONFIGURE_DEPENDS ${_dir}/*_test.cpp)
  if(NOT _sources)
    continue()
  endif()
  set(_target test_${_module})
  add_executable(${_target} ${_sources})
  target_link_libraries(${_target} PRIVATE trocar_test_main trocar_engine)
  get_target_property(_eigen_inc Eigen3::Eigen INTERFACE_INCLUDE_DIRECTORIES)
  target_include_directories(${_target} SYSTEM PRIVATE ${_eigen_inc})
  target_link_libraries(${_target} PRIVATE trocar::bullet)
  foreach(_lib trocar_meshio trocar_scripting trocar_metrics trocar_vtk trocar_bench)
    if(TARGET ${_lib})
      if(_lib STREQUAL "trocar_bench")
      # Benchmark and validation cases register themselves at static-initialisation time, so the
      # whole archive is linked (otherwise the linker drops their unreferenced object files).
      target_link_libraries(${_target} PRIVATE "$<LINK_LIBRARY:WHOLE_ARCHIVE,trocar_bench>")
    else()
      target_link_libraries(${_target} PRIVATE ${_lib})
    endif()
    endif()
  endforeach()
  # Extra per-module settings (e.g. a plugin the test loads) live in tests/<module>/module.cmake.
  if(EXISTS ${_dir}/module.cmake)
    include(${_dir}/module.cmake)
  endif()
  trocar_warnings(${_target})
  catch_discover_tests(${_target} TEST_PREFIX "${_module}: " PROPERTIES TIMEOUT 600)
endforeach()
