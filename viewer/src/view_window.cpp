// ViewerWindow and KeyboardMouseDevice: see view_window.h.
#include "trocar/viewer/view_window.h"

#include <vtkCallbackCommand.h>
#include <vtkCommand.h>
#include <vtkInteractorStyle.h>
#include <vtkObjectFactory.h>
#include <vtkRenderWindow.h>
#include <vtkRenderWindowInteractor.h>
#include <vtkSmartPointer.h>

#include <chrono>
#include <cmath>

namespace trocar::viewer {

// ---- KeyboardMouseDevice -----------------------------------------------------------------------

KeyboardMouseDevice::KeyboardMouseDevice(const Vec3& start_tip) : tip_(start_tip) {}

haptics::DeviceLimits KeyboardMouseDevice::limits() const {
  haptics::DeviceLimits l;  // a mouse renders no force: generous limits, nothing is clamped away
  l.max_force = 100.0;
  l.max_force_rate = 1e6;
  return l;
}

haptics::DeviceStatus KeyboardMouseDevice::read(double now, haptics::DeviceInput* out) {
  std::lock_guard<std::mutex> lock(mutex_);
  out->time = now;
  out->position = tip_;
  out->linear_velocity = Vec3{};
  out->angular_velocity = Vec3{};
  out->orientation = haptics::Quat{std::cos(0.5 * roll_), axis_.x * std::sin(0.5 * roll_),
                                   axis_.y * std::sin(0.5 * roll_), axis_.z * std::sin(0.5 * roll_)};
  out->jaw_angle = jaw_closed_ ? 0.0 : 0.5236;
  out->buttons = buttons_ | (jaw_closed_ ? kButtonJawClose : kButtonNone);
  return haptics::DeviceStatus::kOk;
}

haptics::DeviceStatus KeyboardMouseDevice::write(const haptics::DeviceOutput& out) {
  std::lock_guard<std::mutex> lock(mutex_);
  force_ = out.force;
  return haptics::DeviceStatus::kOk;
}

void KeyboardMouseDevice::set_frame(const Vec3& image_right, const Vec3& image_up, const Vec3& shaft_axis) {
  std::lock_guard<std::mutex> lock(mutex_);
  right_ = image_right;
  up_ = image_up;
  axis_ = shaft_axis;
}

bool KeyboardMouseDevice::key(const std::string& k, bool down) {
  std::lock_guard<std::mutex> lock(mutex_);
  auto button = [&](std::uint32_t bit) {
    buttons_ = down ? (buttons_ | bit) : (buttons_ & ~bit);
    return true;
  };
  if (k == "1") return button(kButtonStapleFire);
  if (k == "2") return button(kButtonCautery);
  if (!down) return false;
  const double s = kKeyStep;
  if (k == "w" || k == "W" || k == "Up") tip_ = tip_ + s * up_;
  else if (k == "s" || k == "S" || k == "Down") tip_ = tip_ - s * up_;
  else if (k == "d" || k == "D" || k == "Right") tip_ = tip_ + s * right_;
  else if (k == "a" || k == "A" || k == "Left") tip_ = tip_ - s * right_;
  else if (k == "i" || k == "I") tip_ = tip_ + s * axis_;
  else if (k == "k" || k == "K") tip_ = tip_ - s * axis_;
  else if (k == "q" || k == "Q") roll_ -= kRollStep;
  else if (k == "e" || k == "E") roll_ += kRollStep;
  else if (k == "space") jaw_closed_ = !jaw_closed_;
  else return false;
  return true;
}

void KeyboardMouseDevice::drag(double dx, double dy) {
  std::lock_guard<std::mutex> lock(mutex_);
  tip_ = tip_ + (kPixelStep * dx) * right_ + (kPixelStep * dy) * up_;
}

void KeyboardMouseDevice::wheel(int clicks) {
  std::lock_guard<std::mutex> lock(mutex_);
  tip_ = tip_ + (kKeyStep * clicks) * axis_;
}

Vec3 KeyboardMouseDevice::tip() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return tip_;
}
bool KeyboardMouseDevice::jaw_closed() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return jaw_closed_;
}
Vec3 KeyboardMouseDevice::last_force() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return force_;
}

std::unique_ptr<haptics::Device> forwarding_device(KeyboardMouseDevice& keys) {
  struct Forward final : haptics::Device {
    KeyboardMouseDevice* d;
    explicit Forward(KeyboardMouseDevice* dev) : d(dev) {}
    const char* name() const override { return d->name(); }
    haptics::DeviceLimits limits() const override { return d->limits(); }
    haptics::DeviceStatus read(double now, haptics::DeviceInput* out) override { return d->read(now, out); }
    haptics::DeviceStatus write(const haptics::DeviceOutput& out) override { return d->write(out); }
  };
  return std::make_unique<Forward>(&keys);
}

// ---- interactor style: the mapping above, no camera manipulation --------------------------------

namespace {

class TrainerStyle : public vtkInteractorStyle {
 public:
  static TrainerStyle* New();
  vtkTypeMacro(TrainerStyle, vtkInteractorStyle)
  KeyboardMouseDevice* device = nullptr;

  void OnKeyPress() override {
    vtkRenderWindowInteractor* i = this->GetInteractor();
    const std::string k = i->GetKeySym() ? i->GetKeySym() : "";
    if (k == "Escape") {
      i->ExitCallback();  // same path as the window manager's close button
      return;
    }
    if (device) device->key(k, true);
  }
  void OnKeyRelease() override {
    vtkRenderWindowInteractor* i = this->GetInteractor();
    if (device && i->GetKeySym()) device->key(i->GetKeySym(), false);
  }
  void OnChar() override {}  // no VTK default keys (wireframe, quit, ...)
  void OnLeftButtonDown() override {
    dragging_ = true;
    this->GetInteractor()->GetEventPosition(last_);
  }
  void OnLeftButtonUp() override { dragging_ = false; }
  void OnMouseMove() override {
    if (!dragging_ || !device) return;
    int p[2];
    this->GetInteractor()->GetEventPosition(p);
    device->drag(p[0] - last_[0], p[1] - last_[1]);  // VTK display y is up
    last_[0] = p[0];
    last_[1] = p[1];
  }
  void OnMouseWheelForward() override {
    if (device) device->wheel(1);
  }
  void OnMouseWheelBackward() override {
    if (device) device->wheel(-1);
  }

 private:
  bool dragging_ = false;
  int last_[2] = {0, 0};
};
vtkStandardNewMacro(TrainerStyle);

void on_exit(vtkObject*, unsigned long, void* client, void*) { static_cast<std::atomic<bool>*>(client)->store(true); }

Vec3 unit_or(const Vec3& v, const Vec3& fallback) {
  const double n = norm(v);
  return n > 1e-12 ? (1.0 / n) * v : fallback;
}

}  // namespace

// ---- ViewerWindow ---------------------------------------------------------------------------

ViewerWindow::ViewerWindow(FrameBuffer& buffer, ViewerSettings settings)
    : buffer_(buffer), settings_(std::move(settings)) {
  settings_.view.offscreen = false;
}

ViewerWindow::~ViewerWindow() {
  request_close();
  join();
}

void ViewerWindow::start() {
  if (thread_.joinable()) return;
  thread_ = std::thread([this] { run(); });
}

void ViewerWindow::inject_key(const std::string& keysym) {
  std::lock_guard<std::mutex> lock(keys_mutex_);
  pending_keys_.push_back(keysym);
}

void ViewerWindow::join() {
  if (thread_.joinable()) thread_.join();
}

void ViewerWindow::run() {
  using clock = std::chrono::steady_clock;
  // every VTK object of the window lives and dies in this thread
  SceneRenderer renderer(settings_.view);
  auto* window = static_cast<vtkRenderWindow*>(renderer.vtk_render_window());
  auto interactor = vtkSmartPointer<vtkRenderWindowInteractor>::New();
  interactor->SetRenderWindow(window);
  auto style = vtkSmartPointer<TrainerStyle>::New();
  style->device = settings_.input;
  interactor->SetInteractorStyle(style);
  std::atomic<bool> exit_seen{false};
  auto exit_cb = vtkSmartPointer<vtkCallbackCommand>::New();
  exit_cb->SetCallback(&on_exit);
  exit_cb->SetClientData(&exit_seen);
  interactor->AddObserver(vtkCommand::ExitEvent, exit_cb);
  interactor->Initialize();

  const auto period = std::chrono::duration<double>(1.0 / std::max(settings_.max_fps, 1.0));
  const auto t0 = clock::now();
  auto next = t0;
  bool have_frame = false;
  while (!exit_seen.load() && !close_requested_.load()) {
    if (simulate_close_.exchange(false)) interactor->ExitCallback();
    interactor->ProcessEvents();
    std::vector<std::string> keys;
    {
      std::lock_guard<std::mutex> lock(keys_mutex_);
      keys.swap(pending_keys_);
    }
    for (const std::string& k : keys) {  // through the interactor, as the X event handler does
      interactor->SetKeyEventInformation(0, 0, 0, 0, k.c_str());
      interactor->InvokeEvent(vtkCommand::KeyPressEvent, nullptr);
      interactor->InvokeEvent(vtkCommand::KeyReleaseEvent, nullptr);
    }
    if (exit_seen.load()) break;
    const bool fresh = buffer_.acquire();
    have_frame = have_frame || fresh;
    if (have_frame) {  // re-render every period (also redraws after expose/resize)
      const ViewFrame& f = buffer_.front();
      renderer.render(f);
      if (settings_.input && f.snapshot.camera.present && !f.snapshot.instruments.empty()) {
        const CameraSnapshot& c = f.snapshot.camera;
        const Vec3 right = unit_or(cross(c.view_direction, c.up), Vec3{1, 0, 0});
        const InstrumentSnapshot& is = f.snapshot.instruments.front();
        settings_.input->set_frame(right, c.up, unit_or(is.tip - is.port, Vec3{0, 0, -1}));
      }
      const std::uint64_t n = frames_.fetch_add(1) + 1;  // after set_frame: showing() implies the mapping is set
      const double wall = std::chrono::duration<double>(clock::now() - t0).count();
      if (wall > 0) fps_.store(static_cast<double>(n) / wall);
    }
    next += std::chrono::duration_cast<clock::duration>(period);
    const auto now = clock::now();
    if (next > now)
      std::this_thread::sleep_until(next);
    else
      next = now;  // fell behind: do not try to catch up with a burst
  }
  closed_.store(true);
  interactor->TerminateApp();
  window->Finalize();
}

}  // namespace trocar::viewer
