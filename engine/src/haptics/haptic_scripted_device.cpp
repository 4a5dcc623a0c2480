// Keyframe interpolation and the scripted device (trocar/haptics/scripted_device.h).
#include "trocar/haptics/scripted_device.h"

#include <algorithm>
#include <cmath>
#include <utility>

#include "trocar/diagnostics.h"

namespace trocar::haptics {
namespace {

// Catmull-Rom tangent (m/s) at keyframe i, with one-sided differences at the ends.
Vec3 tangent(const std::vector<Keyframe>& k, std::size_t i) {
  const std::size_t n = k.size();
  if (n < 2) return {};
  const std::size_t lo = i == 0 ? 0 : i - 1;
  const std::size_t hi = i + 1 >= n ? n - 1 : i + 1;
  return (k[hi].position - k[lo].position) / (k[hi].t - k[lo].t);
}

// Index of the segment [t_i, t_{i+1}) holding t, for t in [t_0, t_{n-1}); `hint` speeds up
// monotone queries.
std::size_t find_segment(const std::vector<Keyframe>& k, double t, std::size_t hint) {
  if (hint + 1 < k.size() && k[hint].t <= t) {
    while (hint + 2 < k.size() && k[hint + 1].t <= t) ++hint;
    return hint;
  }
  auto it = std::upper_bound(k.begin(), k.end(), t,
                             [](double value, const Keyframe& key) { return value < key.t; });
  const std::size_t idx = static_cast<std::size_t>(it - k.begin());
  return idx == 0 ? 0 : std::min(idx - 1, k.size() - 2);
}

DeviceInput at_key(const Keyframe& key, double t) {
  DeviceInput in;
  in.time = t;
  in.position = key.position;
  in.orientation = normalized(key.orientation);
  in.jaw_angle = key.jaw_angle;
  in.buttons = key.buttons;
  return in;
}

DeviceInput sample_segment(const std::vector<Keyframe>& k, std::size_t i, double t) {
  const Keyframe& a = k[i];
  const Keyframe& b = k[i + 1];
  const double h = b.t - a.t;
  const double u = (t - a.t) / h;
  const double u2 = u * u, u3 = u2 * u;
  const Vec3 m0 = tangent(k, i) * h;
  const Vec3 m1 = tangent(k, i + 1) * h;
  DeviceInput in;
  in.time = t;
  in.position = (2 * u3 - 3 * u2 + 1) * a.position + (u3 - 2 * u2 + u) * m0 +
                (-2 * u3 + 3 * u2) * b.position + (u3 - u2) * m1;
  in.linear_velocity = ((6 * u2 - 6 * u) * a.position + (3 * u2 - 4 * u + 1) * m0 +
                        (-6 * u2 + 6 * u) * b.position + (3 * u2 - 2 * u) * m1) /
                       h;
  const Quat qa = normalized(a.orientation);
  const Quat qb = normalized(b.orientation);
  in.orientation = slerp(qa, qb, u);
  in.angular_velocity = angular_velocity(qa, dot(qa, qb) < 0.0 ? Quat{-qb.w, -qb.x, -qb.y, -qb.z} : qb, h);
  in.jaw_angle = a.jaw_angle + u * (b.jaw_angle - a.jaw_angle);
  in.buttons = u >= 1.0 ? b.buttons : a.buttons;  // at exactly t[i+1] the next key's buttons hold
  return in;
}

}  // namespace

Result<void> validate_keyframes(const std::vector<Keyframe>& keys, const std::string& source) {
  if (keys.empty()) return make_error(source, "no keyframes");
  for (std::size_t i = 0; i < keys.size(); ++i) {
    const Keyframe& k = keys[i];
    const std::string where = source + ": keyframe " + std::to_string(i);
    if (!std::isfinite(k.t) || !is_finite(k.position) || !is_finite(k.orientation) ||
        !std::isfinite(k.jaw_angle)) {
      return make_error(where, "value is not finite");
    }
    if (!(norm(k.orientation) > 1e-9)) return make_error(where, "orientation quaternion is zero");
    if (i > 0 && !(k.t > keys[i - 1].t)) {
      return make_error(where, "time " + std::to_string(k.t) + " s is not after the previous " +
                                   std::to_string(keys[i - 1].t) + " s");
    }
  }
  return {};
}

DeviceInput sample_keyframes(const std::vector<Keyframe>& keys, double t) {
  // harmless answer for the programmer error: a device at rest at the origin
  if (!TROCAR_ASSERT(!keys.empty(), "sample_keyframes: no keyframes")) return at_key(Keyframe{}, t);
  if (keys.size() == 1 || t < keys.front().t) return at_key(keys.front(), t);
  if (t > keys.back().t) return at_key(keys.back(), t);
  return sample_segment(keys, find_segment(keys, t, 0), t);
}

ScriptedDevice::ScriptedDevice(std::vector<Keyframe> keys, std::string name, DeviceLimits limits)
    : keys_(std::move(keys)), name_(std::move(name)), limits_(limits) {
  const Result<void> ok = validate_keyframes(keys_, name_);
  if (!ok.ok()) {
    const std::string msg = "ScriptedDevice: " + ok.error().message();
    ::trocar::detail::report_assert("validate_keyframes(keys).ok()", __FILE__, __LINE__, msg.c_str());
    // harmless: without keys the device reads at rest at the origin (read() never indexes empty keys)
    if (keys_.empty()) keys_.push_back(Keyframe{});
  }
}

Result<ScriptedDevice> ScriptedDevice::from_csv(const std::string& path, DeviceLimits limits) {
  auto keys = load_keyframes_csv(path);
  if (!keys) return keys.error();
  return ScriptedDevice(std::move(keys).value(), "scripted:" + path, limits);
}

DeviceStatus ScriptedDevice::read(double now, DeviceInput* out) {
  if (keys_.size() == 1 || now < keys_.front().t) {
    *out = at_key(keys_.front(), now);
  } else if (now > keys_.back().t) {
    *out = at_key(keys_.back(), now);
  } else {
    hint_ = find_segment(keys_, now, hint_);
    *out = sample_segment(keys_, hint_, now);
  }
  return DeviceStatus::kOk;
}

DeviceStatus ScriptedDevice::write(const DeviceOutput& out) {
  last_output_ = out;
  ++writes_;
  return DeviceStatus::kOk;
}

}  // namespace trocar::haptics
