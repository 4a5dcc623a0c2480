// Ending a session from outside: SIGINT / SIGTERM (or a host) ask run_session() to stop; it ends at
// the next physics step and is stored as aborted with the reason ("interrupted by SIGINT"), so the
// database never holds a session stuck in 'running' (docs/security.md).
#pragma once

namespace trocar::session {

/// Asks the running session to stop; `signal_number` (SIGINT, SIGTERM, or 0 for a host request) is
/// named in the reason. Async-signal-safe.
void request_stop(int signal_number) noexcept;
/// The pending request: the signal number + 1 (so 0 means none). Async-signal-safe.
int stop_request() noexcept;
/// Forgets a pending request (run_session() calls it when a session starts).
void clear_stop() noexcept;
/// "interrupted by SIGINT" and so on.
const char* stop_reason(int request) noexcept;
/// Installs SIGINT and SIGTERM handlers that call request_stop(); a second signal of either kind
/// takes the default action (the process ends at once), so a stuck process can still be stopped.
void install_stop_signals();

}  // namespace trocar::session
