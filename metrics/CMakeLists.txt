# trocar_metrics: the session store (SQLite, and PostgreSQL with TROCAR_WITH_POSTGRESQL), the
# recorder thread, metrics, scoring and reports. libpq is used only by the files in src/postgres/.
file(GLOB _sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
if(TROCAR_WITH_POSTGRESQL)
  file(GLOB _pg_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/postgres/*.cpp)
else()
  set(_pg_sources ${CMAKE_CURRENT_SOURCE_DIR}/src/postgres_absent/store_postgres_absent.cpp)
endif()
trocar_library(metrics SOURCES ${_sources} ${_pg_sources})
target_link_libraries(trocar_metrics PUBLIC trocar_engine PRIVATE SQLite::SQLite3)
if(TROCAR_WITH_POSTGRESQL)
  target_link_libraries(trocar_metrics PRIVATE PostgreSQL::PostgreSQL)
endif()
