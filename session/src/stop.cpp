// request_stop() and the signal handlers: see trocar/session/stop.h.
#include "trocar/session/stop.h"

#include <atomic>
#include <csignal>

namespace trocar::session {

namespace {
std::atomic<int> g_request{0};
static_assert(std::atomic<int>::is_always_lock_free, "the stop request is set from a signal handler");

extern "C" void on_stop_signal(int sig) {
  // the first signal asks for a clean end; the next one of either kind ends the process
  struct sigaction dfl {};
  dfl.sa_handler = SIG_DFL;
  sigemptyset(&dfl.sa_mask);
  sigaction(SIGINT, &dfl, nullptr);
  sigaction(SIGTERM, &dfl, nullptr);
  request_stop(sig);
}
}  // namespace

void request_stop(int signal_number) noexcept { g_request.store(signal_number + 1); }
int stop_request() noexcept { return g_request.load(); }
void clear_stop() noexcept { g_request.store(0); }

const char* stop_reason(int request) noexcept {
  switch (request - 1) {
    case SIGINT: return "interrupted by SIGINT";
    case SIGTERM: return "interrupted by SIGTERM";
    case 0: return "stopped by the host";
    default: return "interrupted by a signal";
  }
}

void install_stop_signals() {
  struct sigaction sa {};
  sa.sa_handler = on_stop_signal;
  sigemptyset(&sa.sa_mask);
  sa.sa_flags = 0;  // no SA_RESTART: a blocking sleep returns early
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);
}

}  // namespace trocar::session
