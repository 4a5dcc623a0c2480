cmake_minimum_required(VERSION 3.25)  # policies of the project, also in script mode
# Every header under a library's include/ folder is in the list the header check compiled
# (cmake/TrocarHeaderCheck.cmake), so a library without trocar_library() or a header outside
# the glob cannot escape the check.
file(STRINGS ${LIST} _checked)
file(GLOB_RECURSE _headers RELATIVE ${SRC} ${SRC}/*/include/*.h ${SRC}/*/*/include/*.h)
set(_missing "")
foreach(_h ${_headers})
  if(_h MATCHES "^(build|bench|tests|examples)")
    continue()  # bench/ is the benchmarks' own library, not installed
  endif()
  string(REGEX REPLACE "^.*include/" "" _rel ${_h})
  if(NOT _rel IN_LIST _checked)
    list(APPEND _missing ${_h})
  endif()
endforeach()
list(LENGTH _checked _n)
if(_missing)
  message(FATAL_ERROR "public headers not compiled on their own: ${_missing}")
endif()
message(STATUS "${_n} public headers compiled on their own")
