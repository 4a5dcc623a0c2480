# tests/session: the tests read perf_counters with SQLite directly and run the `trocar` command.
target_link_libraries(${_target} PRIVATE SQLite::SQLite3)
add_dependencies(${_target} trocar)
target_compile_definitions(${_target} PRIVATE TROCAR_EXE="$<TARGET_FILE:trocar>")
