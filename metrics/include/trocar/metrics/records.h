// Fixed-size records that real-time threads hand to the recorder, and the plain structs the store
// reads back. Everything here is trivially copyable so it can live in a lock-free ring queue.
#pragma once

#include <cstdint>
#include <string>
#include <type_traits>

#include "trocar/vec3.h"

namespace trocar::metrics {

/// One tool sample at the haptic rate (about 1 kHz per instrument).
/// Floats, not doubles: float32 resolves 10 nm at 0.1 m and halves the bytes on disk; the session
/// clock stays a double so 30 minutes at 1 kHz keep microsecond resolution.
struct ToolSample {
  double t = 0.0;                        // s, session time (0 = session start)
  float pos[3] = {0, 0, 0};              // m, tool tip position, world frame
  float quat[4] = {1, 0, 0, 0};          // unit quaternion (w, x, y, z), tool orientation
  float vel[3] = {0, 0, 0};              // m/s, tip velocity
  float force[3] = {0, 0, 0};            // N, tissue force on the instrument tip (World::instrument_force),
                                         // what the force metrics score
  float device_force[3] = {0, 0, 0};     // N, force sent to the device (after the haptic stages:
                                         // clamp, rate limit, fade; the handle force)
  float jaw = 0.0f;                      // rad, jaw opening angle (0 = closed)
  std::uint16_t buttons = 0;             // InstrumentButton bits (trocar/instrument_buttons.h)
  std::uint8_t instrument = 0;           // 0..kMaxInstruments-1, index into the session's tools
  std::uint8_t pad = 0;
};
static_assert(std::is_trivially_copyable_v<ToolSample>);
// 8 (t) + 17 floats * 4 + 2 + 1 + 1 = 80.
static_assert(sizeof(ToolSample) == 80, "ToolSample layout changed: update the packing in sample_codec");

constexpr int kMaxInstruments = 8;

/// An event as real-time code emits it: a type name and a short JSON payload, both fixed-size so
/// that pushing never allocates. Longer strings are truncated (and flagged `truncated`).
struct EventRecord {
  double t = 0.0;           // s, session time
  char type[32] = {};       // e.g. "tear", "grasp", "step_start"; NUL-terminated
  char payload[216] = {};   // JSON object text, NUL-terminated; empty means {}
  std::uint8_t truncated = 0;
  std::uint8_t pad[7] = {};
};
static_assert(std::is_trivially_copyable_v<EventRecord>);
static_assert(sizeof(EventRecord) == 264);

/// Fills an EventRecord from strings, truncating (never allocating).
EventRecord make_event(double t, const char* type, const char* payload_json = "");

inline Vec3 to_vec3(const float p[3]) { return Vec3{p[0], p[1], p[2]}; }
/// |tissue force on the tip|, N.
inline double force_magnitude(const ToolSample& s) {
  return norm(Vec3{s.force[0], s.force[1], s.force[2]});
}
/// |force sent to the device|, N.
inline double device_force_magnitude(const ToolSample& s) {
  return norm(Vec3{s.device_force[0], s.device_force[1], s.device_force[2]});
}

/// An event read back from the store.
struct StoredEvent {
  double t = 0.0;            // s
  std::string type;
  std::string payload_json;  // "{}" when empty
};

/// One procedure step (e.g. "dissect peritoneal flap"), written by the scenario when it ends.
struct StepResult {
  std::string name;
  double t_start = 0.0;   // s
  double t_end = 0.0;     // s
  bool completed = true;  // false when the step was skipped or abandoned
  int order = 0;          // position in the scenario's expected order
};

/// A computed metric value. `instrument` is -1 for session-wide values.
struct MetricValue {
  std::string name;       // e.g. "path_length"
  int instrument = -1;
  double value = 0.0;
  std::string unit;       // "m", "s", "N", "rad", "1", "N*s", "count"
  std::string source = "builtin";  // "builtin" or "scenario"
};

}  // namespace trocar::metrics
