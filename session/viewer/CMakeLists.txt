# trocar_session_viewer: see ../CMakeLists.txt.
file(GLOB _sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
trocar_library(session_viewer SOURCES ${_sources})
target_link_libraries(trocar_session_viewer PUBLIC trocar_session trocar_viewer)
