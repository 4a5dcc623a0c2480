// Performance metrics computed from a session's tool samples, events and step results.
//
// Every metric is a pure function of stored data, so a session's metrics can be recomputed offline
// (replay) and must match what was stored at the end of the session. Definitions, units and where
// they differ from the literature (domain notes §4) are in docs/metrics.md; the short form is next
// to each function. Samples of one instrument are passed time-ordered; quantities integrated over
// time use sample-and-hold (sample i lasts t[i+1] - t[i]; the last sample lasts 0).
#pragma once

#include <optional>
#include <span>
#include <string>
#include <vector>

#include "trocar/metrics/json.h"
#include "trocar/metrics/records.h"
#include "trocar/result.h"
#include "trocar/vec3.h"

namespace trocar::metrics {

/// A pinhole camera's view volume: points inside count as "in view".
struct CameraFrustum {
  Vec3 eye;                     // m, camera position
  Vec3 forward{0, 0, -1};       // view direction (normalised internally)
  Vec3 up{0, 1, 0};             // image up direction (orthogonalised internally)
  double vertical_fov = 1.0472; // rad, full vertical field of view (default 60 degrees)
  double aspect = 4.0 / 3.0;    // width / height
  double near_m = 0.005;        // m
  double far_m = 0.3;           // m
};

/// A trocar port: the pivot an instrument passes through, for insertion depth.
struct Port {
  int instrument = 0;
  Vec3 position;  // m
};

/// Parameters of the metric definitions. Defaults are stated in docs/metrics.md with their source.
struct MetricSettings {
  double move_speed = 0.01;          // m/s, tip speed above which the instrument is moving
  double move_merge_gap = 0.1;       // s, moving intervals closer than this are one movement
  double move_min_duration = 0.05;   // s, shorter moving intervals are jitter, not movements
  double idle_speed = 0.005;         // m/s, tip speed below which the instrument is idle
  double idle_min_duration = 0.5;    // s, idle intervals shorter than this are not counted
  double force_threshold = 2.5;      // N, "safe" force (experts peak at about 2.6 N: Horeman 2010)
  double nonzero_force = 0.01;       // N, force magnitudes at or below this count as zero
  double smoothness_bin = 0.01;      // s, positions are box-averaged into bins this long before jerk
  double reference_path_length = 0;  // m, expert path per instrument for economy; 0 = straight line
  std::string damage_event_type = "tear";  // the engine's tear events (trocar/lua/event_kinds.h)
  std::vector<Port> ports;
  std::optional<CameraFrustum> camera;
};

json::Value to_json(const MetricSettings& s);
/// Reads settings written by to_json; missing keys keep their defaults.
Result<MetricSettings> settings_from_json(const json::Value& v);

/// Everything the metrics need, as read back from the store (or collected live).
struct SessionData {
  double duration_s = 0.0;          // s, session time at the end (total time)
  int instrument_count = 0;
  std::vector<ToolSample> samples;  // all instruments, ordered by (t, instrument)
  std::vector<StoredEvent> events;  // ordered by t
  std::vector<StepResult> steps;
};

/// The samples of one instrument, in time order.
std::vector<ToolSample> instrument_samples(const std::vector<ToolSample>& all, int instrument);

// ---- motion (one instrument's time-ordered samples) ----
/// Sum of distances between consecutive tip positions. m.
double path_length(std::span<const ToolSample> s);
/// Sum of rotation angles between consecutive orientations, 2*acos(|q_i . q_i+1|). rad.
double angular_path(std::span<const ToolSample> s);
/// Swing of the shaft about its port: sum of the angles between successive port-to-tip directions. rad.
double shaft_swing(std::span<const ToolSample> s, const Vec3& port);
/// Tip speed per sample from position differences (forward difference; last = previous). m/s.
std::vector<double> tip_speed(std::span<const ToolSample> s);
/// Moving intervals [t_begin, t_end] (speed > move_speed, merged and filtered as in settings).
std::vector<std::pair<double, double>> movements(std::span<const ToolSample> s, const MetricSettings& m);
/// Time spent in idle intervals (speed < idle_speed for at least idle_min_duration). s.
double idle_time(std::span<const ToolSample> s, const MetricSettings& m);
/// Mean speed while moving: the path length inside the detected movements divided by their total
/// duration (idle time and pauses do not dilute it). 0 without movements. m/s.
double mean_speed(std::span<const ToolSample> s, const MetricSettings& m);
/// Reference path / actual path, in (0, 1]; reference = straight line first-to-last tip position
/// unless settings give one. 1 = no wasted motion. Dimensionless.
double economy_of_motion(std::span<const ToolSample> s, const MetricSettings& m);
/// Log dimensionless jerk of the samples in [t0, t1]: -ln((t1-t0)^3 / v_peak^2 * integral |jerk|^2 dt)
/// (Balasubramanian et al. 2015). Higher (closer to 0) is smoother. Dimensionless.
double log_dimensionless_jerk(std::span<const ToolSample> s, double t0, double t1, const MetricSettings& m);
/// The task phase of one instrument: from the start of its first movement to the end of its last
/// one, each end extended to where the tip is at rest (speed below 1 % of move_speed, at most 0.5 s), so the phase
/// does not depend on how fast the tails cross the threshold ({0,0} without movements). s.
std::pair<double, double> task_phase(std::span<const ToolSample> s, const MetricSettings& m);
/// LDLJ over the whole task phase (one value, Balasubramanian et al. 2015 applied to the complete
/// task as in Gulde & Hermsdörfer 2018): fragments, pauses and how the speed trace is cut into
/// movements do not change it; NaN without movements.
double smoothness(std::span<const ToolSample> s, const MetricSettings& m);
/// Max and time-mean distance from the port to the tip. m. {0,0} without a port.
std::pair<double, double> insertion_depth(std::span<const ToolSample> s, const Vec3& port);
/// True when `p` is inside the camera's view volume.
bool in_view(const CameraFrustum& c, const Vec3& p);
/// Time the tip spends outside the camera's view. s.
double time_out_of_view(std::span<const ToolSample> s, const CameraFrustum& c);

// ---- force (one instrument) ----
enum class ForceKind {
  Tissue,  // ToolSample::force: tissue force on the tip, from the physics
  Device,  // ToolSample::device_force: the force sent to the device after the haptic stages
};
struct ForceStats {
  double peak = 0;            // N, max |F|
  double rms = 0;             // N, sqrt(time-mean |F|^2) over the instrument's sampled time
  double mean_nonzero = 0;    // N, time-mean |F| over the time |F| > nonzero_force
  double time_above = 0;      // s, time with |F| > force_threshold
  double impulse_above = 0;   // N*s, integral of (|F| - force_threshold) while above it
};
ForceStats force_stats(std::span<const ToolSample> s, const MetricSettings& m, ForceKind kind = ForceKind::Tissue);

/// Counts events of the given type.
int count_events(const std::vector<StoredEvent>& events, const std::string& type);

/// All built-in metrics of a session, in a fixed order (names and units: docs/metrics.md).
std::vector<MetricValue> compute_metrics(const SessionData& data, const MetricSettings& m);

/// Finds a metric by name and instrument (-1 = session-wide); nullptr when absent.
const MetricValue* find_metric(const std::vector<MetricValue>& values, const std::string& name,
                               int instrument = -1);

}  // namespace trocar::metrics
