// `trocar run --view`: a session with the trainee's window (viewer thread + mouse/keyboard device).
#pragma once

#if TROCAR_SCRIPTING_AVAILABLE && TROCAR_VTK_AVAILABLE
#include <functional>
#include <string>

#include "trocar/lua/session.h"

namespace trocar::app {

/// Runs the session with a window. `options.device` "" or "keyboard" = the mouse/keyboard device;
/// anything else is opened as usual (e.g. scripted:expert, shown in the window). Paced in real time.
/// After the session the window shows the score card until it is closed (or for `linger` seconds
/// when the device is not the keyboard; < 0 = until closed). Returns what run_session returns.
Result<lua::SessionResult> run_session_with_view(lua::Scenario& scenario, lua::SessionOptions options,
                                                 double linger);

}  // namespace trocar::app
#endif
