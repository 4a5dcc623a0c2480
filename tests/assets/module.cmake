# tests/assets: the anatomy pipeline with real VTK and Debian's gmsh; the command-line tests run
# the trocar command, which is built first.
if(TARGET trocar)
  add_dependencies(${_target} trocar)
  target_compile_definitions(${_target} PRIVATE TROCAR_CLI="$<TARGET_FILE:trocar>")
else()
  get_target_property(_asset_sources ${_target} SOURCES)
  list(FILTER _asset_sources EXCLUDE REGEX "cli_test\\.cpp$")
  set_property(TARGET ${_target} PROPERTY SOURCES ${_asset_sources})
endif()
# the bad-input tests write foreign .vti files (float labels, mm spacing) with VTK directly
target_link_libraries(${_target} PRIVATE ${TROCAR_VTK_LIBRARIES})
