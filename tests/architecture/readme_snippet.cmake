cmake_minimum_required(VERSION 3.25)  # policies of the project, also in script mode
# The README's embedding example is examples/embed/main.cpp, the program CI builds against the
# installed package, so the snippet cannot rot: the ```cpp block between <!-- embed:begin -->
# and <!-- embed:end --> must be that file, byte for byte.
file(READ ${SRC}/README.md _readme)
file(READ ${SRC}/examples/embed/main.cpp _main)
set(_begin "<!-- embed:begin -->\n```cpp\n")
set(_end "```\n<!-- embed:end -->")
string(FIND "${_readme}" "${_begin}" _b)
string(FIND "${_readme}" "${_end}" _e)
if(_b LESS 0 OR _e LESS _b)
  message(FATAL_ERROR "README.md has no <!-- embed:begin --> ```cpp ... ``` <!-- embed:end --> block")
endif()
string(LENGTH "${_begin}" _bl)
math(EXPR _start "${_b} + ${_bl}")
math(EXPR _len "${_e} - ${_start}")
string(SUBSTRING "${_readme}" ${_start} ${_len} _snippet)
if(NOT _snippet STREQUAL _main)
  message(FATAL_ERROR "README.md's embedding snippet differs from examples/embed/main.cpp; copy the file "
                      "into the block (scripts/readme-embed does)")
endif()
message(STATUS "README's embedding snippet is examples/embed/main.cpp")
