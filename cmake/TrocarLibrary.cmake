# trocar_library(<name> SOURCES <files...>): one Trocar library from the folder that calls it.
#
# Target trocar_<name>, alias Trocar::<name> (the name a host uses after find_package(Trocar)),
# public headers in <folder>/include (installed to <prefix>/include), private ones in <folder>/src.
# The target is added to the TrocarTargets export set, so `cmake --install` ships it.
function(trocar_library name)
  cmake_parse_arguments(ARG "" "" "SOURCES" ${ARGN})
  set(target trocar_${name})
  add_library(${target} STATIC ${ARG_SOURCES})
  add_library(Trocar::${name} ALIAS ${target})
  set_target_properties(${target} PROPERTIES EXPORT_NAME ${name})
  target_include_directories(${target}
    PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
           $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>
    PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
  trocar_warnings(${target})
  install(TARGETS ${target} EXPORT TrocarTargets
          ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
          LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
  install(DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
  # every public header, for the header self-containment check (cmake/TrocarHeaderCheck.cmake)
  file(GLOB_RECURSE _headers CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/include/*.h)
  set_property(GLOBAL APPEND PROPERTY TROCAR_PUBLIC_HEADERS_${name} ${_headers})
  set_property(GLOBAL APPEND PROPERTY TROCAR_LIBRARIES ${name})
endfunction()
