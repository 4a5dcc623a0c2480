# trocar_viewer: everything that draws with VTK 9 (Debian's 9.1): the laparoscope's view of a
# world's render snapshot with the HUD, the interactive window with its mouse/keyboard device, and
# the offscreen plots of the benchmarks. It reads the engine's render snapshot and never the
# scripting, metrics or session layers.
file(GLOB _sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
trocar_library(viewer SOURCES ${_sources})
target_link_libraries(trocar_viewer PUBLIC trocar_engine PRIVATE ${TROCAR_VTK_LIBRARIES})
# VTK's object factories (OpenGL render window, FreeType text) register through autoinit.
vtk_module_autoinit(TARGETS trocar_viewer MODULES ${TROCAR_VTK_LIBRARIES})
