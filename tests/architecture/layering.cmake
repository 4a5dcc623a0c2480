cmake_minimum_required(VERSION 3.25)  # policies of the project, also in script mode
# The arrows point one way: each folder may include only its own headers and those of the layers
# below it. CMake already links nothing upward; this catches an include that would only work by
# accident (a header found through another target's include path).
#   folder               may not include
set(_rules
  "engine|trocar/(lua|metrics|session|viewer)/|lua\\.h|lua\\.hpp|sqlite3\\.h|libpq|vtk[A-Z]|assimp/"
  "scripting|trocar/(metrics|session|viewer)/|sqlite3\\.h|libpq|vtk[A-Z]"
  "metrics|trocar/(lua|session|viewer)/|lua\\.h|libpq|vtk[A-Z]"
  "session|sqlite3\\.h|libpq"
  "viewer|trocar/(lua|metrics|session)/|lua\\.h|sqlite3\\.h|libpq"
  "tools|trocar/(lua|metrics|session|viewer)/|lua\\.h|sqlite3\\.h|libpq")
set(_bad "")
foreach(_r ${_rules})
  string(FIND "${_r}" "|" _bar)
  string(SUBSTRING "${_r}" 0 ${_bar} _folder)
  math(EXPR _from "${_bar} + 1")
  string(SUBSTRING "${_r}" ${_from} -1 _forbidden)
  file(GLOB_RECURSE _files ${SRC}/${_folder}/*.h ${SRC}/${_folder}/*.cpp)
  foreach(_f ${_files})
    if(_folder STREQUAL "engine" AND _f MATCHES "/mesh/src/surface_loader_assimp\\.cpp$")
      continue()  # the one file that is the assimp import (TROCAR_WITH_ASSIMP)
    endif()
    set(_forbidden_here "${_forbidden}")
    if(_folder STREQUAL "metrics" AND _f MATCHES "/metrics/src/postgres/[^/]+$")
      # the PostgreSQL backend, the only files that may use libpq (TROCAR_WITH_POSTGRESQL)
      string(REPLACE "|libpq" "" _forbidden_here "${_forbidden}")
    endif()
    file(STRINGS ${_f} _includes REGEX "^#include")
    foreach(_i ${_includes})
      if(_i MATCHES "${_forbidden_here}")
        file(RELATIVE_PATH _rel ${SRC} ${_f})
        list(APPEND _bad "${_rel}: ${_i}")
      endif()
    endforeach()
  endforeach()
endforeach()
if(_bad)
  string(REPLACE ";" "\n  " _bad "${_bad}")
  message(FATAL_ERROR "includes that point up a layer:\n  ${_bad}")
endif()
message(STATUS "no include points up a layer")
