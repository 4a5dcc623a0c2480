# trocar_metrics: the session store (SQLite), the recorder thread, metrics, scoring and reports.
file(GLOB _sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
trocar_library(metrics SOURCES ${_sources})
target_link_libraries(trocar_metrics PUBLIC trocar_engine PRIVATE SQLite::SQLite3)
