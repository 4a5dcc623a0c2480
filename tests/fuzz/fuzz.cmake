# Fuzz targets (docs/security.md): tests/fuzz/fuzz_<name>.cpp each define LLVMFuzzerTestOneInput for
# one decoder or loader. Every configuration builds them and CTest runs each over its committed
# corpus, tests/fuzz/corpus/<name>/ ("fuzz: <name> corpus"):
#  - TROCAR_LIBFUZZER=OFF (the default, any compiler): linked with tests/fuzz/plain_driver.cpp, a
#    main() that feeds every corpus file once;
#  - TROCAR_LIBFUZZER=ON (clang, scripts/fuzz): linked with libFuzzer (-fsanitize=fuzzer); the corpus
#    run is `fuzz_<name> -runs=0 corpus/<name>`, and scripts/fuzz runs the same binaries for longer.
# A target whose library this configuration does not build is left out, with a configure line.
option(TROCAR_LIBFUZZER "link the fuzz targets with libFuzzer (needs clang)" OFF)
set(_fuzz_dir ${CMAKE_CURRENT_SOURCE_DIR}/fuzz)
if(TROCAR_LIBFUZZER)
  include(CheckCXXSourceCompiles)
  set(CMAKE_REQUIRED_LINK_OPTIONS -fsanitize=fuzzer)
  check_cxx_source_compiles(
    "#include <cstddef>\n#include <cstdint>\nextern \"C\" int LLVMFuzzerTestOneInput(const std::uint8_t*, std::size_t) { return 0; }"
    TROCAR_HAVE_LIBFUZZER)
  unset(CMAKE_REQUIRED_LINK_OPTIONS)
  if(NOT TROCAR_HAVE_LIBFUZZER)
    message(FATAL_ERROR "TROCAR_LIBFUZZER=ON but ${CMAKE_CXX_COMPILER} cannot link -fsanitize=fuzzer "
                        "(use clang++ and install libclang-rt-dev; scripts/fuzz does both)")
  endif()
endif()

# name:library pairs
foreach(_pair samples:trocar_metrics keyframe_csv:trocar_engine gmsh:trocar_mesh
              scoring_json:trocar_metrics scenario:trocar_scripting)
  string(REPLACE ":" ";" _pair "${_pair}")
  list(GET _pair 0 _name)
  list(GET _pair 1 _lib)
  if(NOT TARGET ${_lib})
    message(STATUS "tests/fuzz: fuzz_${_name} left out (this configuration has no ${_lib})")
    continue()
  endif()
  set(_target fuzz_${_name})
  if(TROCAR_LIBFUZZER)
    add_executable(${_target} ${_fuzz_dir}/fuzz_${_name}.cpp)
    target_link_options(${_target} PRIVATE -fsanitize=fuzzer)
    set(_runs -runs=0 -timeout=20 -rss_limit_mb=4096)
  else()
    add_executable(${_target} ${_fuzz_dir}/fuzz_${_name}.cpp ${_fuzz_dir}/plain_driver.cpp)
    set(_runs)
  endif()
  target_link_libraries(${_target} PRIVATE ${_lib})
  target_include_directories(${_target} PRIVATE ${PROJECT_SOURCE_DIR})
  target_compile_definitions(${_target} PRIVATE TROCAR_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  trocar_warnings(${_target})
  # the scenario loader also reads the shipped scenarios in place (a copy in the corpus would rot)
  set(_extra)
  if(_name STREQUAL "scenario")
    set(_extra ${PROJECT_SOURCE_DIR}/scenarios/drills ${PROJECT_SOURCE_DIR}/scenarios/tutorial)
  endif()
  add_test(NAME "fuzz: ${_name} corpus" COMMAND ${_target} ${_runs} ${_fuzz_dir}/corpus/${_name} ${_extra})
  set_tests_properties("fuzz: ${_name} corpus" PROPERTIES TIMEOUT 300)
endforeach()
