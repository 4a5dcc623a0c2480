# The `trocar` command. Each subcommand lives in its own apps/trocar/cmd_*.cpp and registers
# itself with the command table (apps/trocar/command.h), so adding one touches no shared file.
file(GLOB TROCAR_APP_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/trocar/*.cpp)
add_executable(trocar ${TROCAR_APP_SOURCES})
target_include_directories(trocar PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/trocar)
target_link_libraries(trocar PRIVATE trocar_engine)
foreach(_lib trocar_meshio trocar_scripting trocar_metrics trocar_vtk trocar_bench)
  if(TARGET ${_lib})
    if(_lib STREQUAL "trocar_bench")
      # Benchmark and validation cases register themselves at static-initialisation time, so the
      # whole archive is linked (otherwise the linker drops their unreferenced object files).
      target_link_libraries(trocar PRIVATE "$<LINK_LIBRARY:WHOLE_ARCHIVE,trocar_bench>")
    else()
      target_link_libraries(trocar PRIVATE ${_lib})
    endif()
    string(TOUPPER ${_lib} _up)
    target_compile_definitions(trocar PRIVATE ${_up}_AVAILABLE=1)
  endif()
endforeach()
trocar_warnings(trocar)
