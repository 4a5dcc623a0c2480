cmake_minimum_required(VERSION 3.25)  # policies of the project, also in script mode
# cmake -DSRC=<source dir> -DWORK=<scratch dir> -DMODE=check|update -P cmake/TrocarArchitectureDoc.cmake
#
# Configures a scratch tree of SRC (default options, no tests) with `cmake --graphviz`, draws the
# layer picture from that graph (TrocarLayerGraph.cmake) and compares it with the block between
# <!-- layers:begin --> and <!-- layers:end --> in docs/architecture.md (MODE=check: fail with
# the difference when they drift apart) or writes it there (MODE=update: scripts/architecture-graph).
foreach(_v SRC WORK MODE)
  if(NOT ${_v})
    message(FATAL_ERROR "TrocarArchitectureDoc.cmake: -D${_v}=... is required")
  endif()
endforeach()
file(MAKE_DIRECTORY ${WORK})
file(WRITE ${WORK}/CMakeGraphVizOptions.cmake
     "set(GRAPHVIZ_GENERATE_PER_TARGET FALSE)\nset(GRAPHVIZ_GENERATE_DEPENDERS FALSE)\n")
execute_process(COMMAND ${CMAKE_COMMAND} -S ${SRC} -B ${WORK} -DTROCAR_BUILD_TESTS=OFF
                        -DTROCAR_CHECK_HEADERS=OFF --graphviz=${WORK}/trocar.dot
                RESULT_VARIABLE _rc OUTPUT_VARIABLE _out ERROR_VARIABLE _err)
if(NOT _rc EQUAL 0)
  message(FATAL_ERROR "configuring the scratch tree failed:\n${_out}\n${_err}")
endif()
execute_process(COMMAND ${CMAKE_COMMAND} -DDOT=${WORK}/trocar.dot -DOUT=${WORK}/layers.md
                        -P ${SRC}/cmake/TrocarLayerGraph.cmake RESULT_VARIABLE _rc)
if(NOT _rc EQUAL 0)
  message(FATAL_ERROR "drawing the layer graph failed")
endif()
file(READ ${WORK}/layers.md _generated)

set(_doc ${SRC}/docs/architecture.md)
file(READ ${_doc} _text)
set(_begin "<!-- layers:begin -->\n")
set(_end "<!-- layers:end -->")
string(FIND "${_text}" "${_begin}" _b)
string(FIND "${_text}" "${_end}" _e)
if(_b LESS 0 OR _e LESS _b)
  message(FATAL_ERROR "${_doc} has no <!-- layers:begin --> ... <!-- layers:end --> block")
endif()
string(LENGTH "${_begin}" _bl)
math(EXPR _start "${_b} + ${_bl}")
math(EXPR _len "${_e} - ${_start}")
string(SUBSTRING "${_text}" ${_start} ${_len} _current)

if(MODE STREQUAL "update")
  string(SUBSTRING "${_text}" 0 ${_start} _head)
  string(SUBSTRING "${_text}" ${_e} -1 _tail)
  file(WRITE ${_doc} "${_head}${_generated}${_tail}")
  message(STATUS "wrote the layer picture into ${_doc}")
elseif(NOT _current STREQUAL _generated)
  file(WRITE ${WORK}/layers_in_doc.md "${_current}")
  execute_process(COMMAND diff -u ${WORK}/layers_in_doc.md ${WORK}/layers.md OUTPUT_VARIABLE _diff)
  message(FATAL_ERROR "docs/architecture.md's layer picture does not match the CMake graph; "
                      "run scripts/architecture-graph and review the change:\n${_diff}")
else()
  message(STATUS "docs/architecture.md's layer picture matches the CMake graph")
endif()
