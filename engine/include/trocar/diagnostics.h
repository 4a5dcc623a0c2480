// Diagnostics: the host-settable assert and log hooks (the first error tier, programmer errors).
//
// Programmer errors inside the engine (an invalid or stale id, a node index out of range, a broken
// precondition) go through TROCAR_ASSERT, which calls the assert handler. The default handler
// writes "file:line: assertion 'expr' failed: message" to the log handler at LogLevel::kError and
// then, in a debug build of the engine (NDEBUG not defined), aborts; in a release build it returns
// and the engine carries on with the documented harmless result (a null id, an empty span, 0,
// false, or no effect). A host (trainer, test runner) installs its own handler to route reports to
// its log, count them, or break into a debugger. The engine never calls exit().
//
// The log handler receives every message the engine prints (assert reports from the default
// handler, the haptic loop's session lines when the host gave the loop no log function, verbose
// solver traces). Default: the message and a newline on stderr.
//
// Thread rules: the handlers are process-wide. Setting one is atomic and may happen at any time,
// but a handler may still run on another thread for a report that started before the swap, so set
// them once at start-up (and keep an old handler's data alive). Handlers run on the thread that hit
// the report, which may be the physics thread or the haptic thread: they must be thread-safe, must
// not throw, and must not call back into the World that reported (it is mid-call).
#pragma once

#include <cstdint>

namespace trocar {

enum class LogLevel : std::uint8_t {
  kDebug = 0,    ///< traces (solver iterations with verbose settings)
  kInfo = 1,     ///< session progress
  kWarning = 2,  ///< something was ignored or adjusted
  kError = 3,    ///< a programmer error (assert report) or a failure
};

/// "debug", "info", "warning", "error".
const char* log_level_name(LogLevel level);

/// Called for a failed TROCAR_ASSERT. `expr` is the failed condition as written, `file`/`line`
/// where it is checked (engine source), `message` what was wrong (never null; may name the call,
/// e.g. "tissue_state: invalid TissueId"). All strings are valid only during the call. Returning
/// continues with the harmless result; a handler may also abort.
using AssertHandler = void (*)(const char* expr, const char* file, int line, const char* message);

/// Receives one message (no trailing newline), valid only during the call.
using LogHandler = void (*)(LogLevel level, const char* message);

/// Installs `handler`; nullptr restores the default (log at kError, abort in debug builds).
void set_assert_handler(AssertHandler handler);
/// The installed handler (nullptr when the default is active).
AssertHandler assert_handler();

/// Installs `handler`; nullptr restores the default (stderr).
void set_log_handler(LogHandler handler);
/// The installed handler (nullptr when the default is active).
LogHandler log_handler();

/// Sends `message` to the log handler.
void log_message(LogLevel level, const char* message);

/// printf-style log_message; the message is cut at 1023 characters. Does not allocate.
void log_format(LogLevel level, const char* format, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 2, 3)))
#endif
    ;

namespace detail {
/// Reports a failed assertion to the assert handler. Use TROCAR_ASSERT.
void report_assert(const char* expr, const char* file, int line, const char* message);
}  // namespace detail

}  // namespace trocar

/// Checks `expr` in every build type; on failure reports it through the assert handler (see
/// above) and evaluates to false, so the caller can fall back to its harmless result:
///   if (!TROCAR_ASSERT(i >= 0, "tissue_state: invalid TissueId")) return empty_state();
#define TROCAR_ASSERT(expr, message)                                                     \
  ((expr) ? true                                                                         \
          : (::trocar::detail::report_assert(#expr, __FILE__, __LINE__, (message)), false))
