# tests/metrics: a helper process that the crash test starts and kills with SIGKILL.
add_executable(metrics_kill_helper ${_dir}/kill_helper.cpp)
target_link_libraries(metrics_kill_helper PRIVATE trocar_metrics)
trocar_warnings(metrics_kill_helper)
add_dependencies(${_target} metrics_kill_helper)
target_compile_definitions(${_target} PRIVATE TROCAR_METRICS_KILL_HELPER="$<TARGET_FILE:metrics_kill_helper>")
# the tests talk to SQLite directly (schema checks, foreign databases)
target_link_libraries(${_target} PRIVATE SQLite::SQLite3)
# the PostgreSQL backend's tests run against a real server that CTest starts once for the module
# (a fixture: start before the first case, stop after the last) from scripts/pg-test-server
if(TROCAR_WITH_POSTGRESQL)
  target_compile_definitions(${_target} PRIVATE TROCAR_TEST_POSTGRESQL=1)
  target_link_libraries(${_target} PRIVATE PostgreSQL::PostgreSQL)
  set(_pg_state ${CMAKE_BINARY_DIR}/pg-test-server.state)
  add_test(NAME "metrics: postgresql test server start"
           COMMAND ${PROJECT_SOURCE_DIR}/scripts/pg-test-server start ${_pg_state})
  add_test(NAME "metrics: postgresql test server stop"
           COMMAND ${PROJECT_SOURCE_DIR}/scripts/pg-test-server stop ${_pg_state})
  set_tests_properties("metrics: postgresql test server start" PROPERTIES FIXTURES_SETUP trocar_pg TIMEOUT 120)
  set_tests_properties("metrics: postgresql test server stop" PROPERTIES FIXTURES_CLEANUP trocar_pg TIMEOUT 120)
  set(TROCAR_MODULE_TEST_PROPERTIES FIXTURES_REQUIRED trocar_pg ENVIRONMENT TROCAR_TEST_PG_STATE=${_pg_state})
else()
  target_compile_definitions(${_target} PRIVATE TROCAR_TEST_POSTGRESQL=0)
endif()
