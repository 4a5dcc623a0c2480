# trocar_scripting: Lua 5.4 scenarios on top of the engine.
file(GLOB TROCAR_SCRIPTING_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
if(TROCAR_SCRIPTING_SOURCES)
  find_package(PkgConfig REQUIRED)
  pkg_check_modules(LUA54 REQUIRED IMPORTED_TARGET lua5.4)
  add_library(trocar_scripting STATIC ${TROCAR_SCRIPTING_SOURCES})
  target_include_directories(trocar_scripting PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include
                                              PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
  target_link_libraries(trocar_scripting PUBLIC trocar_engine PRIVATE PkgConfig::LUA54)
  # Mesh files are optional (trocar_meshio exists once its sources do); the session runner stores
  # sessions through trocar_metrics when it exists (it is configured after this folder, hence the
  # generator expressions).
  if(TARGET trocar_meshio)
    target_link_libraries(trocar_scripting PUBLIC trocar_meshio)
    target_compile_definitions(trocar_scripting PRIVATE TROCAR_MESHIO_AVAILABLE=1)
  endif()
  target_link_libraries(trocar_scripting PUBLIC $<TARGET_NAME_IF_EXISTS:trocar_metrics>)
  target_compile_definitions(trocar_scripting PRIVATE
    $<$<TARGET_EXISTS:trocar_metrics>:TROCAR_METRICS_AVAILABLE=1>)
  trocar_warnings(trocar_scripting)
endif()
