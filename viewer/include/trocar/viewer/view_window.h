// The trainee's window: a render thread that shows the newest ViewFrame, and a mouse/keyboard
// device so a scenario can be tried without a haptic device.
//
// Threads: the host (session) thread steps the physics, fills FrameBuffer::back() between steps
// and publishes it; the ViewerWindow thread owns every VTK object, takes the newest frame
// (wait-free), renders at up to `max_fps` and handles window events. Closing the window (window
// manager close button or Esc) sets closed(); the host then ends the session cleanly.
//
// Mouse/keyboard mapping (KeyboardMouseDevice; moves are of the instrument tip, in the camera
// image as the trainee sees it):
//   W / S or Up / Down       tip up / down in the image         (1.5 mm per key press or repeat)
//   A / D or Left / Right    tip left / right in the image
//   I / K or mouse wheel     insert / retract along the shaft
//   left-button drag         tip follows the mouse in the image plane (0.1 mm per pixel)
//   Q / E                    roll the instrument -/+ 10 degrees about the shaft (the device's
//                            orientation; the engine's bridge turns the jaw plane by its twist)
//   Space                    toggle the jaws (open <-> closed)
//   1 / 2 (held)             buttons: staple fire (bit 1) / cautery (bit 2), InstrumentButton bits
//   Esc or closing the window ends the session (it is still scored and stored)
#pragma once

#include <atomic>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "trocar/haptics/device.h"
#include "trocar/viewer/view_frame.h"
#include "trocar/viewer/view_renderer.h"

namespace trocar::viewer {

/// A haptics::Device driven by the viewer's mouse and keyboard. read()/write() come from the
/// session thread; the key/mouse calls from the viewer thread; a mutex guards the few bytes of
/// state for the length of a copy.
class KeyboardMouseDevice final : public haptics::Device {
 public:
  /// `start_tip`: initial tip position (m). Moves are in the camera's image frame (right, up) and
  /// along the instrument shaft, both set by the viewer from the frames it shows.
  explicit KeyboardMouseDevice(const Vec3& start_tip);
  const char* name() const override { return "keyboard-mouse"; }
  haptics::DeviceLimits limits() const override;
  haptics::DeviceStatus read(double now, haptics::DeviceInput* out) override;
  haptics::DeviceStatus write(const haptics::DeviceOutput& out) override;

  // viewer-thread side
  /// Camera image axes (unit, world) and the shaft direction (port -> tip, unit).
  void set_frame(const Vec3& image_right, const Vec3& image_up, const Vec3& shaft_axis);
  /// A key pressed (down = true) or released, by X keysym name ("w", "Up", "space", "1", ...).
  /// Returns true if the key belongs to the mapping.
  bool key(const std::string& keysym, bool down);
  /// Mouse drag in pixels (right, up positive).
  void drag(double dx_px, double dy_px);
  /// Mouse wheel clicks (+ = insert).
  void wheel(int clicks);

  Vec3 tip() const;
  bool jaw_closed() const;
  Vec3 last_force() const;

  static constexpr double kKeyStep = 0.0015;   // m per key press
  static constexpr double kPixelStep = 0.0001; // m per pixel of drag
  static constexpr double kRollStep = 0.1745;  // rad per key press

 private:
  mutable std::mutex mutex_;
  Vec3 tip_;
  Vec3 right_{1, 0, 0}, up_{0, 0, 1}, axis_{0, 0, -1};
  double roll_ = 0.0;
  bool jaw_closed_ = false;
  std::uint32_t buttons_ = 0;
  Vec3 force_;
};

/// A device for the session that forwards to `keys` (which must outlive it): the session owns and
/// destroys what SessionOptions::make_device returns, the viewer keeps the KeyboardMouseDevice.
std::unique_ptr<haptics::Device> forwarding_device(KeyboardMouseDevice& keys);

struct ViewerSettings {
  ViewOptions view;                    // offscreen is forced off
  double max_fps = 60.0;               // render rate cap
  KeyboardMouseDevice* input = nullptr;  // may be null (scripted device: keys do nothing)
};

class ViewerWindow {
 public:
  ViewerWindow(FrameBuffer& buffer, ViewerSettings settings);
  ~ViewerWindow();  // request_close() + join()
  ViewerWindow(const ViewerWindow&) = delete;
  ViewerWindow& operator=(const ViewerWindow&) = delete;

  /// Opens the window and starts the render thread.
  void start();
  /// The window has been closed (by the user, Esc, simulate_user_close() or request_close()).
  bool closed() const { return closed_.load(); }
  /// The window is open and has rendered at least one frame.
  bool showing() const { return frames_.load() > 0 && !closed(); }
  /// The host asks the window to close (e.g. at the end of the session); returns at once.
  void request_close() { close_requested_.store(true); }
  /// Makes the render thread close the window through the same path as the window manager's close
  /// button (the interactor's exit callback). For tests and scripted demos.
  void simulate_user_close() { simulate_close_.store(true); }
  /// Queues a key press + release (X keysym name) that the render thread delivers through the
  /// interactor and its style, exactly as a real key event. For tests and scripted demos.
  void inject_key(const std::string& keysym);
  void join();

  std::uint64_t frames_rendered() const { return frames_.load(); }
  /// Mean render rate over the window's life, frames per wall-clock second.
  double mean_fps() const { return fps_.load(); }

 private:
  void run();
  FrameBuffer& buffer_;
  ViewerSettings settings_;
  std::thread thread_;
  std::atomic<bool> closed_{false}, close_requested_{false}, simulate_close_{false};
  std::atomic<std::uint64_t> frames_{0};
  std::atomic<double> fps_{0.0};
  std::mutex keys_mutex_;
  std::vector<std::string> pending_keys_;
};

}  // namespace trocar::viewer
