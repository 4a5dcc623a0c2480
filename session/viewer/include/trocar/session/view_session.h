// A session in the trainee's window (`trocar run --view`): the viewer thread draws the latest frame
// while the session runs; the mouse/keyboard device drives the instrument unless another is given.
#pragma once

#include <functional>
#include <string>

#include "trocar/session/session.h"

namespace trocar::session {

/// Runs the session with a window. `options.device` "" or "keyboard" = the mouse/keyboard device;
/// anything else is opened as usual (e.g. scripted:expert, shown in the window). Paced in real time.
/// After the session the window shows the score card until it is closed (or for `linger` seconds
/// when the device is not the keyboard; < 0 = until closed). Returns what run_session returns.
Result<SessionResult> run_session_with_view(lua::Scenario& scenario, SessionOptions options,
                                                 double linger);

}  // namespace trocar::session
