// Registers the windowed session for `trocar run --view` (see run_view.h).
#include "run_view.h"

#include "trocar/session/view_session.h"

namespace trocar::app {
namespace {

const bool registered = (run_with_view() = &session::run_session_with_view, true);

}  // namespace
}  // namespace trocar::app
