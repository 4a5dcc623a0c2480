// trocar bench haptics: the 1 kHz haptic loop against a scripted instrument while physics steps a
// ~5k-node tissue on another thread at 1000/500/250/100 Hz.
//
// Scene: a 17^3 cubic lattice with face diagonals (4913 nodes, 5 mm spacing, 8 cm block) pinned at the bottom, no
// gravity (so it starts at rest); the
// instrument grasps the top-centre node through an attachment spring-damper (ka, ca) and pulls it
// up and sideways along a scripted loop. Physics reads the latest device reading, steps the tissue
// by 1/H s (the anchor moving on with the device velocity across the 1 ms sub-steps) and publishes
// the local model of the force on the device:
//   F0 = ka (x_node - x0) + ca (v_node - v0),  K = -k_eff I,  D = -ca I
// where k_eff is the grasp stiffness (attachment in series with the tissue) estimated on line from
// force and position changes between steps (a filtered secant). The tissue's own vibration between
// steps is predicted by neither model; it sets the floor of the jumps. The haptic thread runs the local
// linear model; an observer on the same thread evaluates a zero-order-hold core on the same
// readings and models, so both force signals come from one run.
//
// Reported: loop period p50/p99/p99.9/max, missed-deadline fraction, largest per-tick force jump
// for both modes (after the safety layers, and raw), achieved physics rate.
#include <time.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <thread>
#include <vector>

#include "trocar/bench/benchmark.h"
#include "trocar/haptics/haptic_loop.h"
#include "trocar/haptics/scripted_device.h"
#include "trocar/mesh_builders.h"
#include "trocar/step.h"

namespace trocar::bench {
namespace {

using namespace trocar::haptics;

constexpr const char* kUsage =
    "usage: trocar bench haptics [--seconds N] [--physics-hz H] [--json]\n"
    "  Runs the 1 kHz haptic loop against a scripted instrument that grasps and pulls a 4913-node\n"
    "  tissue stepped at H Hz (1000, 500, 250 or 100; default 100) on another thread, for N s\n"
    "  (default 5). Reports loop period percentiles, missed deadlines and the largest force jump\n"
    "  between two ticks for the local linear model and for a zero-order hold.\n"
    "  --json prints one object: period_p50_us, period_p99_us, period_p999_us, period_max_us,\n"
    "  missed_fraction, max_force_jump_n_linear, max_force_jump_n_hold, ...";

constexpr double kSpacing = 0.005;       // m
constexpr int kSide = 17;                // nodes per edge: 17^3 = 4913
constexpr double kSpringK = 5.0;         // N/m per spring (soft tissue block, ~1 kPa scale)
constexpr double kNodeMass = 1.25e-4;    // kg: 1000 kg/m^3 * (5 mm)^3
constexpr double kSpringC = 0.002;       // N*s/m axial damping per spring
constexpr double kNodeDamping = 0.02;    // N*s/m per node
constexpr double kGraspK = 100.0;        // N/m, attachment (grasper jaw) stiffness
constexpr double kGraspC = 0.02;         // N*s/m (c/m of the grasped node well inside the explicit limit)
constexpr double kStableDt = 1e-3;       // s, largest explicit sub-step (2/omega_max is ~1.6 ms here)

struct Scene {
  TissueModel model;
  std::int32_t grasped = 0;
  Vec3 grasp_rest;
};

Result<Scene> build_scene() {
  CubicLatticeDef def;
  def.nx = def.ny = def.nz = kSide;
  def.spacing = kSpacing;
  def.body_diagonals = false;  // structural + face diagonals: 18 springs per interior node
  auto lattice = build_cubic_lattice(def);
  if (!lattice) return lattice.error();
  Scene s;
  s.model = std::move(lattice).value();
  TissueModel& m = s.model;
  const double top = (kSide - 1) * kSpacing, mid = 0.5 * top;
  double best = 1e9;
  for (std::int32_t i = 0; i < m.node_count(); ++i) {
    const Vec3& p = m.node_rest_pos[static_cast<std::size_t>(i)];
    m.node_mass[static_cast<std::size_t>(i)] = kNodeMass;
    m.node_damping[static_cast<std::size_t>(i)] = kNodeDamping;
    m.node_kind[static_cast<std::size_t>(i)] = p.z < 0.5 * kSpacing ? NodeKind::kPinned : NodeKind::kFree;
    const double d = norm(p - Vec3{mid, mid, top});
    if (d < best) {
      best = d;
      s.grasped = i;
    }
  }
  for (std::size_t e = 0; e < m.spring_stiffness.size(); ++e) {
    m.spring_stiffness[e] = kSpringK;
    m.spring_damping[e] = kSpringC;
  }
  s.grasp_rest = m.node_rest_pos[static_cast<std::size_t>(s.grasped)];
  if (auto ok = validate_model(m); !ok) return ok.error();
  return s;
}

std::vector<Keyframe> grasp_script(const Vec3& start, double seconds) {
  // Lift 1 cm and circle +-12 mm in x-z at 1 Hz (peak speed ~75 mm/s, a brisk laparoscopic
  // motion), keyframes every 50 ms (Catmull-Rom between).
  std::vector<Keyframe> keys;
  const double w = 2.0 * 3.14159265358979323846 * 1.0;
  for (double t = 0.0; t <= seconds + 0.5; t += 0.05) {
    Keyframe k;
    k.t = t;
    const double ramp = std::min(1.0, t / 0.5);
    k.position = start + Vec3{0.012 * std::sin(w * t) * ramp, 0.0,
                              ramp * (0.010 + 0.012 * (1.0 - std::cos(w * t)) * 0.5)};
    k.buttons = kButtonJawClose;
    keys.push_back(k);
  }
  return keys;
}

struct Observer {
  std::vector<double> periods;  // s, preallocated
  std::size_t count = 0;
  HapticCore hold;
  bool have_prev = false;
  Vec3 prev_lin, prev_hold, prev_raw_lin, prev_raw_hold;
  double jump_lin = 0.0, jump_hold = 0.0, raw_jump_lin = 0.0, raw_jump_hold = 0.0;
  double max_force = 0.0;
  explicit Observer(const HapticSettings& s) : hold(s) {}
};

void observe(void* user, const TickRecord& rec) {
  auto* o = static_cast<Observer*>(user);
  if (rec.index > 0 && o->count < o->periods.size()) o->periods[o->count++] = rec.period;
  const TickResult h = o->hold.tick(rec.now, DeviceStatus::kOk, rec.result->input, *rec.model);
  const Vec3 lin = rec.result->output.force;
  const Vec3 raw_lin = rec.result->raw_force;
  const Vec3 hold = h.output.force;
  const Vec3 raw_hold = h.raw_force;
  // Jumps count once physics is publishing (both cores then have a model).
  const bool live = rec.model->sequence > 0 && !(rec.result->flags & kTickNoModel);
  if (live && o->have_prev) {
    o->jump_lin = std::max(o->jump_lin, norm(lin - o->prev_lin));
    o->jump_hold = std::max(o->jump_hold, norm(hold - o->prev_hold));
    o->raw_jump_lin = std::max(o->raw_jump_lin, norm(raw_lin - o->prev_raw_lin));
    o->raw_jump_hold = std::max(o->raw_jump_hold, norm(raw_hold - o->prev_raw_hold));
  }
  o->have_prev = live;
  o->prev_lin = lin;
  o->prev_hold = hold;
  o->prev_raw_lin = raw_lin;
  o->prev_raw_hold = raw_hold;
  o->max_force = std::max(o->max_force, norm(lin));
}

double percentile(std::vector<double> v, double q) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  const std::size_t i = std::min(v.size() - 1, static_cast<std::size_t>(q * (v.size() - 1) + 0.5));
  return v[i];
}

void sleep_until_ns(std::int64_t ns) {
  timespec ts{static_cast<time_t>(ns / 1000000000LL), static_cast<long>(ns % 1000000000LL)};
  while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &ts, nullptr) != 0) {
  }
}

std::int64_t mono_ns() {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<std::int64_t>(ts.tv_sec) * 1000000000LL + ts.tv_nsec;
}

int usage(const std::string& msg) {
  std::fprintf(stderr, "trocar bench haptics: %s\n%s\n", msg.c_str(), kUsage);
  return 2;
}

int run(const std::vector<std::string>& args) {
  double seconds = 5.0;
  int hz = 100;
  bool json = false;
  for (std::size_t i = 0; i < args.size(); ++i) {
    const std::string& a = args[i];
    auto value = [&](const char* name, std::string* out) {
      if (i + 1 >= args.size()) return false;
      (void)name;
      *out = args[++i];
      return true;
    };
    std::string v;
    if (a == "--json") {
      json = true;
    } else if (a == "--seconds") {
      if (!value("--seconds", &v)) return usage("--seconds needs a value");
      char* end = nullptr;
      seconds = std::strtod(v.c_str(), &end);
      if (end == v.c_str() || *end || !(seconds > 0.0) || seconds > 3600.0)
        return usage("--seconds must be a number in (0, 3600]");
    } else if (a == "--physics-hz") {
      if (!value("--physics-hz", &v)) return usage("--physics-hz needs a value");
      hz = std::atoi(v.c_str());
      if (v != std::to_string(hz) || (hz != 1000 && hz != 500 && hz != 250 && hz != 100))
        return usage("--physics-hz must be 1000, 500, 250 or 100");
    } else {
      return usage("unknown option '" + a + "'");
    }
  }
  FILE* log = json ? stderr : stdout;

  auto scene_r = build_scene();
  if (!scene_r) {
    std::fprintf(stderr, "trocar bench haptics: %s\n", scene_r.error().message().c_str());
    return 1;
  }
  Scene& scene = scene_r.value();
  std::fprintf(log, "haptics: tissue %d nodes, %d springs\n", scene.model.node_count(),
               scene.model.spring_count());

  ScriptedDevice device(grasp_script(scene.grasp_rest, seconds), "scripted:grasp-and-pull");
  HapticSettings hs;
  hs.limits.max_force = 7.9;         // Touch X peak
  hs.limits.max_force_rate = 5000.0; // N/s: high enough that the jumps are the models', not the limiter's
  hs.limits.damping = 0.5;
  hs.stall_timeout = 0.1;
  HapticSettings hold_settings = hs;
  hold_settings.mode = ForceMode::kZeroOrderHold;
  Observer obs(hold_settings);
  obs.periods.assign(static_cast<std::size_t>(seconds * 1000.0) + 2000, 0.0);

  StepSettings ss;
  ss.integrator = Integrator::kSymplecticEuler;
  const int substeps = static_cast<int>(std::ceil(1.0 / hz / kStableDt - 1e-9));
  ss.dt = 1.0 / hz / substeps;  // one step() call per sub-step, so the anchor can move between them
  TissueState state = make_rest_state(scene.model);
  StepWorkspace ws;

  HapticLoop loop;
  LoopOptions lo;
  lo.observer = observe;
  lo.observer_user = &obs;
  lo.log = [](void* u, const char* m) { std::fprintf(static_cast<FILE*>(u), "%s\n", m); };
  lo.log_user = log;
  if (auto ok = loop.start(device, hs, lo); !ok) {
    std::fprintf(stderr, "trocar bench haptics: %s\n", ok.error().message().c_str());
    return 1;
  }
  std::fprintf(log, "haptics: loop at 1 kHz, physics at %d Hz (%d sub-steps of %.3f ms), %.1f s...\n",
               hz, substeps, 1e3 * ss.dt, seconds);
  std::fflush(log);

  // Physics thread: this (main) thread, paced at H Hz with absolute deadlines.
  std::uint64_t steps = 0, flagged = 0;
  double k_eff = 0.5 * kGraspK, k_eff_sum = 0.0;  // N/m
  Vec3 prev_x, prev_v, prev_f;
  double step_seconds_total = 0.0, step_seconds_max = 0.0;
  const std::int64_t period_ns = 1000000000LL / hz;
  // Physics starts from the first real device reading (the exchange holds zeros before it).
  for (int i = 0; i < 5000 && norm(loop.latest_input().position) == 0.0; ++i) {
    std::this_thread::sleep_for(std::chrono::microseconds(200));
  }
  std::int64_t next = mono_ns();
  const std::int64_t end = next + static_cast<std::int64_t>(seconds * 1e9);
  Attachment grasp;
  grasp.node = scene.grasped;
  grasp.stiffness = kGraspK;
  grasp.damping = kGraspC;
  StepInputs in;
  in.gravity = {0.0, 0.0, 0.0};  // the block starts at rest, no settling needed
  in.attachments = std::span<const Attachment>(&grasp, 1);
  while (mono_ns() < end && loop.running()) {
    const DeviceInput dev = loop.latest_input();
    const std::int64_t t0 = mono_ns();
    StepReport rep;
    grasp.anchor_vel = dev.linear_velocity;
    for (int sub = 0; sub < substeps; ++sub) {  // the device keeps moving during the step
      grasp.anchor = dev.position + dev.linear_velocity * (sub * ss.dt);
      rep.flags |= step(scene.model, state, in, ss, ws).flags;
    }
    const double dt_step = static_cast<double>(mono_ns() - t0) * 1e-9;
    step_seconds_total += dt_step;
    step_seconds_max = std::max(step_seconds_max, dt_step);
    ++steps;
    const std::size_t g = static_cast<std::size_t>(scene.grasped);
    LocalForceModel m;
    m.sequence = steps;
    m.t0 = dev.time;
    m.x0 = dev.position;
    m.v0 = dev.linear_velocity;
    const Vec3 f_now = kGraspK * (state.pos[g] - dev.position) + kGraspC * (state.vel[g] - dev.linear_velocity);
    // Secant estimate of the grasp stiffness along the device motion since the last step (the
    // damping part of the force change removed), clamped to [0, ka] and low-pass filtered.
    const Vec3 dx = dev.position - prev_x;
    if (steps > 1 && norm(dx) > 2e-5) {
      const Vec3 df = (f_now - prev_f) + kGraspC * (dev.linear_velocity - prev_v);
      const double k_sec = std::clamp(-dot(df, dx) / norm2(dx), 0.0, kGraspK);
      k_eff += 0.2 * (k_sec - k_eff);
    }
    prev_x = dev.position;
    prev_v = dev.linear_velocity;
    prev_f = f_now;
    k_eff_sum += k_eff;
    m.f0 = f_now;
    m.stiffness = Mat3::diagonal(-k_eff);
    m.damping = Mat3::diagonal(-kGraspC);
    if (rep.flags & kStepNonFinite) {
      m.flags = kModelBad;
      ++flagged;
    }
    loop.publish(m);
    next += period_ns;
    if (mono_ns() < next) {
      sleep_until_ns(next);
    } else {
      next = mono_ns();  // behind: step again at once, do not burst to catch up
    }
  }
  loop.stop();
  const LoopReport& rr = loop.report();

  std::vector<double> p(obs.periods.begin(), obs.periods.begin() + static_cast<long>(obs.count));
  const double p50 = percentile(p, 0.5) * 1e6, p99 = percentile(p, 0.99) * 1e6;
  const double p999 = percentile(p, 0.999) * 1e6, pmax = rr.max_period * 1e6;
  const double missed = rr.ticks ? static_cast<double>(rr.missed) / static_cast<double>(rr.ticks) : 0.0;
  const double physics_rate = static_cast<double>(steps) / seconds;
  const double step_ms_mean = steps ? 1e3 * step_seconds_total / static_cast<double>(steps) : 0.0;

  std::fprintf(log, "haptics: %llu ticks, SCHED_FIFO %s\n", static_cast<unsigned long long>(rr.ticks),
               rr.realtime ? "granted" : "not permitted (normal priority)");
  std::fprintf(log, "  period p50 %.1f us, p99 %.1f us, p99.9 %.1f us, max %.1f us; missed %.5f\n",
               p50, p99, p999, pmax, missed);
  std::fprintf(log, "  physics %.1f steps/s achieved (target %d), step mean %.3f ms, max %.3f ms\n",
               physics_rate, hz, step_ms_mean, 1e3 * step_seconds_max);
  std::fprintf(log, "  largest force jump per tick: local linear %.4f N, zero-order hold %.4f N "
               "(ratio %.1f); raw model %.4f vs %.4f N\n",
               obs.jump_lin, obs.jump_hold, obs.jump_lin > 0 ? obs.jump_hold / obs.jump_lin : 0.0,
               obs.raw_jump_lin, obs.raw_jump_hold);
  std::fprintf(log, "  mean k_eff %.1f N/m (attachment %.0f N/m)\n",
               steps ? k_eff_sum / static_cast<double>(steps) : 0.0, kGraspK);
  std::fprintf(log, "  peak force %.3f N; clamped %llu, rate-limited %llu, stalled %llu ticks\n",
               obs.max_force, static_cast<unsigned long long>(rr.counters.clamped),
               static_cast<unsigned long long>(rr.counters.rate_limited),
               static_cast<unsigned long long>(rr.counters.stalled));
  if (json) {
    std::printf(
        "{\"benchmark\": \"haptics\", \"seconds\": %.3f, \"physics_hz\": %d, \"nodes\": %d, "
        "\"springs\": %d, \"ticks\": %llu, \"realtime\": %s, \"period_p50_us\": %.2f, "
        "\"period_p99_us\": %.2f, \"period_p999_us\": %.2f, \"period_max_us\": %.2f, "
        "\"missed_fraction\": %.6f, \"max_force_jump_n_linear\": %.5f, "
        "\"max_force_jump_n_hold\": %.5f, \"raw_force_jump_n_linear\": %.5f, "
        "\"raw_force_jump_n_hold\": %.5f, \"peak_force_n\": %.4f, \"physics_steps_per_s\": %.1f, "
        "\"physics_step_ms_mean\": %.4f, \"physics_step_ms_max\": %.4f, \"physics_flagged\": %llu}\n",
        seconds, hz, scene.model.node_count(), scene.model.spring_count(),
        static_cast<unsigned long long>(rr.ticks), rr.realtime ? "true" : "false", p50, p99, p999,
        pmax, missed, obs.jump_lin, obs.jump_hold, obs.raw_jump_lin, obs.raw_jump_hold,
        obs.max_force, physics_rate, step_ms_mean, 1e3 * step_seconds_max,
        static_cast<unsigned long long>(flagged));
  }
  return rr.end_reason == LoopEnd::kDeviceLost ? 1 : 0;
}

BenchmarkRegistration reg{{"haptics", "1 kHz haptic loop vs a 5k-node tissue: jitter, force jumps",
                           kUsage, &run}};

}  // namespace
}  // namespace trocar::bench
