// One tick of the haptic loop: force model, stall fade, clamp, rate limit (trocar/haptics/haptic_core.h).
#include "trocar/haptics/haptic_core.h"

#include <algorithm>
#include <cmath>
#include <string>

namespace trocar::haptics {
namespace {

bool input_is_finite(const DeviceInput& in) {
  return std::isfinite(in.time) && is_finite(in.position) && is_finite(in.orientation) &&
         is_finite(in.linear_velocity) && is_finite(in.angular_velocity) &&
         std::isfinite(in.jaw_angle);
}

// Scales `v` down to length `max_len` if it is longer (max_len <= 0 gives zero).
Vec3 clamp_length(const Vec3& v, double max_len, bool* clamped) {
  *clamped = false;
  if (!(max_len > 0.0)) {
    *clamped = norm2(v) > 0.0;
    return {};
  }
  const double n = norm(v);
  if (n > max_len) {
    *clamped = true;
    return v * (max_len / n);
  }
  return v;
}

}  // namespace

Result<void> validate_settings(const HapticSettings& s) {
  auto bad = [](const char* field, const std::string& what) {
    return make_error(std::string("haptic settings.") + field, what);
  };
  if (!(s.period > 0.0) || !std::isfinite(s.period)) return bad("period", "must be > 0 s");
  if (!(s.stall_timeout > 0.0) || !std::isfinite(s.stall_timeout))
    return bad("stall_timeout", "must be > 0 s");
  if (!(s.fade_time > 0.0) || !(s.fade_time <= 0.05))
    return bad("fade_time", "must be in (0, 0.05] s (force reaches zero within 50 ms)");
  if (!(s.device_timeout > 0.0) || !std::isfinite(s.device_timeout))
    return bad("device_timeout", "must be > 0 s");
  if (!(s.limits.max_force > 0.0) || !std::isfinite(s.limits.max_force))
    return bad("limits.max_force", "must be > 0 N");
  if (!(s.limits.max_force_rate > 0.0) || !std::isfinite(s.limits.max_force_rate))
    return bad("limits.max_force_rate", "must be > 0 N/s");
  if (!(s.limits.max_stiffness > 0.0) || !std::isfinite(s.limits.max_stiffness))
    return bad("limits.max_stiffness", "must be > 0 N/m");
  if (!(s.limits.max_torque >= 0.0) || !std::isfinite(s.limits.max_torque))
    return bad("limits.max_torque", "must be >= 0 N*m");
  if (!(s.limits.damping >= 0.0) || !std::isfinite(s.limits.damping))
    return bad("limits.damping", "must be >= 0 N*s/m");
  return {};
}

HapticCore::HapticCore(const HapticSettings& settings) : settings_(settings) {}

TickResult HapticCore::tick(double now, DeviceStatus read_status, const DeviceInput& reading,
                            const LocalForceModel& model) {
  TickResult r;
  ++counters_.ticks;
  if (!started_) {
    started_ = true;
    last_fresh_input_time_ = now;
    last_sequence_change_ = now;
  }

  // 1. Device reading.
  bool fresh = read_status == DeviceStatus::kOk;
  if (fresh && !input_is_finite(reading)) {
    fresh = false;
    r.flags |= kTickBadInput;
    ++counters_.bad_input;
  }
  if (fresh) {
    last_input_ = reading;
    have_input_ = true;
    last_fresh_input_time_ = now;
  } else {
    r.flags |= kTickDeviceStale;
    ++counters_.device_stale;
    if (read_status == DeviceStatus::kFailed ||
        now - last_fresh_input_time_ > settings_.device_timeout) {
      r.flags |= kTickDeviceLost;
      r.end_session = true;
      r.input = last_input_;
      r.fade = 0.0;
      last_output_ = DeviceOutput{};  // the last command tells the device to let go
      r.output = last_output_;
      return r;
    }
  }
  r.input = last_input_;
  const DeviceInput& in = last_input_;

  // 2. Model force.
  bool good = true;
  if (model.sequence == 0) {
    r.flags |= kTickNoModel;
    good = false;
  } else {
    if (model.sequence != last_sequence_) {
      last_sequence_ = model.sequence;
      last_sequence_change_ = now;
      ++counters_.models_seen;
    }
    if (now - last_sequence_change_ > settings_.stall_timeout) {
      r.flags |= kTickStalled;
      ++counters_.stalled;
      good = false;
    }
    if ((model.flags & kModelBad) != 0u || !model_is_finite(model)) {
      r.flags |= kTickBadModel;
      ++counters_.bad_model;
      good = false;
    }
  }
  DeviceOutput target;
  if (good && have_input_) {
    if (settings_.mode == ForceMode::kLocalLinear) {
      // Stiffness limit: the local Jacobian K may not be stiffer than the device renders
      // passively. ||K||_inf (max absolute row sum) bounds the spectral norm of a symmetric K, so
      // scaling K by max_stiffness / ||K||_inf keeps every direction within the limit. F0 (the
      // force at the update instant) is untouched; only the slope between updates is softened.
      double row_max = 0.0;
      for (int i = 0; i < 3; ++i) {
        const double row = std::abs(model.stiffness.m[3 * i]) + std::abs(model.stiffness.m[3 * i + 1]) +
                           std::abs(model.stiffness.m[3 * i + 2]);
        row_max = std::max(row_max, row);
      }
      if (row_max > settings_.limits.max_stiffness) {
        LocalForceModel softened = model;
        const double f = settings_.limits.max_stiffness / row_max;
        for (double& k : softened.stiffness.m) k *= f;
        target.force = evaluate_linear(softened, now, in.position, in.linear_velocity);
        r.flags |= kTickStiffnessLimited;
        ++counters_.stiffness_limited;
      } else {
        target.force = evaluate_linear(model, now, in.position, in.linear_velocity);
      }
    } else {
      target.force = evaluate_hold(model);
    }
    target.torque = model.torque;
    r.raw_force = target.force;
    if (!is_finite(target.force) || !is_finite(target.torque)) {  // overflow of finite inputs
      r.flags |= kTickBadModel;
      ++counters_.bad_model;
      good = false;
    }
  }

  // 3. Fade on stall or bad state; zero when no model has been published yet.
  if (!good) {
    if (r.flags & kTickNoModel) {
      fading_ = false;
      target = DeviceOutput{};
      r.fade = 0.0;
      // Rate limiting below still applies, so a reset of the model never jumps the output.
    } else {
      if (!fading_) {
        fading_ = true;
        fade_start_ = now;
        fade_from_ = last_output_;
      }
      const double u = (now - fade_start_) / settings_.fade_time;
      // 1e-9 absorbs clock rounding so the ramp reaches exactly zero at fade_time.
      r.fade = u >= 1.0 - 1e-9 ? 0.0 : 1.0 - u;
      last_output_.force = fade_from_.force * r.fade;
      last_output_.torque = fade_from_.torque * r.fade;
      r.output = last_output_;
      return r;
    }
  } else {
    fading_ = false;
  }

  // 4. Clamp, then rate limit against the previous command.
  bool force_clamped = false, torque_clamped = false;
  target.force = clamp_length(target.force, settings_.limits.max_force, &force_clamped);
  // A device without torque output (max_torque 0) just drops the torque; that is not clamping.
  target.torque = settings_.limits.max_torque > 0.0
                      ? clamp_length(target.torque, settings_.limits.max_torque, &torque_clamped)
                      : Vec3{};
  if (force_clamped || torque_clamped) {
    r.flags |= kTickClamped;
    ++counters_.clamped;
  }
  const double max_step = settings_.limits.max_force_rate * settings_.period;
  bool limited = false;
  const Vec3 df = clamp_length(target.force - last_output_.force, max_step, &limited);
  if (limited) {
    r.flags |= kTickRateLimited;
    ++counters_.rate_limited;
  }
  last_output_.force = last_output_.force + df;
  last_output_.torque = target.torque;

  // 5. Finite by construction; this guard keeps it so whatever changes above.
  if (!is_finite(last_output_.force) || !is_finite(last_output_.torque)) last_output_ = {};
  r.output = last_output_;
  return r;
}

}  // namespace trocar::haptics
