// The assert and log hooks (trocar/diagnostics.h).
#include "trocar/diagnostics.h"

#include <atomic>
#include <cstdarg>
#include <cstdio>
#include <cstdlib>

namespace trocar {

namespace {

std::atomic<AssertHandler> g_assert_handler{nullptr};
std::atomic<LogHandler> g_log_handler{nullptr};

void default_log(LogLevel level, const char* message) {
  if (level == LogLevel::kInfo || level == LogLevel::kDebug) {
    std::fprintf(stderr, "%s\n", message);
  } else {
    std::fprintf(stderr, "trocar %s: %s\n", log_level_name(level), message);
  }
}

void default_assert(const char* expr, const char* file, int line, const char* message) {
  log_format(LogLevel::kError, "%s:%d: assertion '%s' failed: %s", file, line, expr, message);
#ifndef NDEBUG
  std::abort();
#endif
}

}  // namespace

const char* log_level_name(LogLevel level) {
  switch (level) {
    case LogLevel::kDebug: return "debug";
    case LogLevel::kInfo: return "info";
    case LogLevel::kWarning: return "warning";
    case LogLevel::kError: return "error";
  }
  return "error";
}

void set_assert_handler(AssertHandler handler) { g_assert_handler.store(handler, std::memory_order_release); }
AssertHandler assert_handler() { return g_assert_handler.load(std::memory_order_acquire); }
void set_log_handler(LogHandler handler) { g_log_handler.store(handler, std::memory_order_release); }
LogHandler log_handler() { return g_log_handler.load(std::memory_order_acquire); }

void log_message(LogLevel level, const char* message) {
  const LogHandler h = log_handler();
  if (h != nullptr) {
    h(level, message != nullptr ? message : "");
  } else {
    default_log(level, message != nullptr ? message : "");
  }
}

void log_format(LogLevel level, const char* format, ...) {
  char buf[1024];
  va_list args;
  va_start(args, format);
  std::vsnprintf(buf, sizeof buf, format, args);
  va_end(args);
  log_message(level, buf);
}

namespace detail {

void report_assert(const char* expr, const char* file, int line, const char* message) {
  const AssertHandler h = assert_handler();
  const char* m = message != nullptr ? message : "";
  if (h != nullptr) {
    h(expr, file, line, m);
  } else {
    default_assert(expr, file, line, m);
  }
}

}  // namespace detail
}  // namespace trocar
