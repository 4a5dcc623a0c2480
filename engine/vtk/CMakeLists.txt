# trocar_vtk: everything that needs VTK (offscreen plots now; the viewer joins later).
# Debian's VTK 9.1; the components below are the ones the plot and viewer sources use.
find_package(VTK COMPONENTS
  ChartsCore CommonCore CommonDataModel IOImage InteractionStyle RenderingContext2D
  RenderingContextOpenGL2 RenderingCore RenderingFreeType RenderingOpenGL2 ViewsContext2D
  FiltersCore FiltersSources RenderingUI)  # last line: the viewer (view_*.cpp)
if(NOT VTK_FOUND)
  message(STATUS "VTK not found: trocar_vtk is not built")
  return()
endif()
file(GLOB TROCAR_VTK_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(trocar_vtk STATIC ${TROCAR_VTK_SOURCES})
target_include_directories(trocar_vtk PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include
                                      PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(trocar_vtk PUBLIC trocar_engine PRIVATE ${VTK_LIBRARIES})
# VTK's object factories (OpenGL render window, FreeType text) register through autoinit.
vtk_module_autoinit(TARGETS trocar_vtk MODULES ${VTK_LIBRARIES})
trocar_warnings(trocar_vtk)
