# tests/metrics: a helper process that the crash test starts and kills with SIGKILL.
add_executable(metrics_kill_helper ${_dir}/kill_helper.cpp)
target_link_libraries(metrics_kill_helper PRIVATE trocar_metrics)
trocar_warnings(metrics_kill_helper)
add_dependencies(${_target} metrics_kill_helper)
target_compile_definitions(${_target} PRIVATE TROCAR_METRICS_KILL_HELPER="$<TARGET_FILE:metrics_kill_helper>")
# the tests talk to SQLite directly (schema checks, foreign databases)
target_link_libraries(${_target} PRIVATE SQLite::SQLite3)
