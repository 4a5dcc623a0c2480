# trocar_session: the application loop that the `trocar` command and any host call. It owns the
# device choice, the haptic thread (or the synchronous haptic tick), the recorder and the scoring
# of a session, and replay. It sits above scripting and metrics.
file(GLOB _sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
trocar_library(session SOURCES ${_sources})
target_link_libraries(trocar_session PUBLIC trocar_engine trocar_scripting trocar_metrics)

# trocar_session_viewer: a session seen through the viewer (the HUD fed from the procedure, the
# windowed session of `trocar run --view`, the frame at a moment for `trocar snapshot`).
if(TARGET trocar_viewer)
  add_subdirectory(viewer)
endif()
