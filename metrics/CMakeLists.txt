# trocar_metrics: session store (SQLite), metrics, scoring and reports.
file(GLOB TROCAR_METRICS_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
if(TROCAR_METRICS_SOURCES)
  find_package(SQLite3 REQUIRED)
  add_library(trocar_metrics STATIC ${TROCAR_METRICS_SOURCES})
  target_include_directories(trocar_metrics PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include
                                            PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
  target_link_libraries(trocar_metrics PUBLIC trocar_engine PRIVATE SQLite::SQLite3)
  trocar_warnings(trocar_metrics)
endif()
