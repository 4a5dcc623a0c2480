// `trocar run --view` in builds with the viewer: run_view.cpp (compiled only when the build has
// trocar_session_viewer) sets the hook at start-up; in a build without the viewer it stays null
// and `run --view` says so.
#pragma once

#include "trocar/session/session.h"

namespace trocar::app {

/// Runs a session in the trainee's window; `linger` s is how long the score card stays up.
using RunWithViewFn = Result<session::SessionResult> (*)(lua::Scenario& scenario, session::SessionOptions options,
                                                         double linger);

/// The windowed session of this build, or null without the viewer.
RunWithViewFn& run_with_view();

}  // namespace trocar::app
