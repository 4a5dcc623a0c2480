// Records what the engine reports through the assert hook (trocar/diagnostics.h).
//
// test_world installs the recorder for every test case (misuse_capture_test.cpp registers a Catch2
// listener that clears the record and sets the handler when a case starts), so tests that pass bad
// ids on purpose get the documented harmless results in every build type instead of the default
// handler's abort in debug builds, and can check what was reported.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

namespace trocar::test {

struct MisuseReport {
  std::string expr;
  std::string file;
  int line = 0;
  std::string message;
};

/// Reports received since the current test case started (or since clear_misuse()).
const std::vector<MisuseReport>& misuse_reports();
std::size_t misuse_count();
void clear_misuse();
/// The recording handler (what the listener installs), for tests that swap handlers.
void record_misuse(const char* expr, const char* file, int line, const char* message);

}  // namespace trocar::test
