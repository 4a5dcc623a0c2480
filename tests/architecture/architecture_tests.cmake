# tests/architecture: checks of the build itself, run by CTest like the Catch2 suites.
#   layer picture  docs/architecture.md's dependency block is what cmake --graphviz says
#   headers        every public header of every library is compiled on its own
#   layering       engine/, scripting/, metrics/ and viewer/ include nothing from a layer above
#   package        `cmake --install` + find_package(Trocar) in examples/embed: configure, build, run
#   readme         the README's embedding snippet is examples/embed/main.cpp
set(_here ${CMAKE_CURRENT_LIST_DIR})
set(_all_on FALSE)
if(TROCAR_WITH_LUA AND TROCAR_WITH_SQLITE AND TROCAR_WITH_VTK AND TROCAR_WITH_ASSIMP)
  set(_all_on TRUE)
endif()

if(_all_on)  # the picture in the doc is the default (all layers) configuration
  add_test(NAME "architecture: the layer picture in docs/architecture.md matches the CMake graph"
           COMMAND ${CMAKE_COMMAND} -DSRC=${PROJECT_SOURCE_DIR} -DWORK=${PROJECT_BINARY_DIR}/architecture_graph
                   -DMODE=check -P ${PROJECT_SOURCE_DIR}/cmake/TrocarArchitectureDoc.cmake)
  set_tests_properties("architecture: the layer picture in docs/architecture.md matches the CMake graph"
                       PROPERTIES TIMEOUT 300)
endif()

if(TROCAR_CHECK_HEADERS AND _all_on)
  add_test(NAME "architecture: every public header is compiled on its own"
           COMMAND ${CMAKE_COMMAND} -DSRC=${PROJECT_SOURCE_DIR}
                   -DLIST=${PROJECT_BINARY_DIR}/header_check/checked_headers.txt
                   -P ${_here}/headers_covered.cmake)
endif()

add_test(NAME "architecture: lower layers include nothing from the layers above"
         COMMAND ${CMAKE_COMMAND} -DSRC=${PROJECT_SOURCE_DIR} -P ${_here}/layering.cmake)

if(TROCAR_BUILD_APPS)
  add_test(NAME "architecture: a host embeds the installed package (examples/embed)"
           COMMAND ${CMAKE_COMMAND} -DSRC=${PROJECT_SOURCE_DIR} -DBIN=${PROJECT_BINARY_DIR}
                   -DWORK=${PROJECT_BINARY_DIR}/embed_check -DWITH_LUA=${TROCAR_WITH_LUA}
                   -DWITH_SQLITE=${TROCAR_WITH_SQLITE}
                   -P ${_here}/embed_package.cmake)
  set_tests_properties("architecture: a host embeds the installed package (examples/embed)"
                       PROPERTIES TIMEOUT 600)
endif()

add_test(NAME "architecture: the README's embedding snippet is examples/embed/main.cpp"
         COMMAND ${CMAKE_COMMAND} -DSRC=${PROJECT_SOURCE_DIR} -P ${_here}/readme_snippet.cmake)
