// Reports for educators: one session, one trainee's learning curves and progress to proficiency,
// or the cohort, as text, JSON, CSV or a self-contained HTML page with inline SVG plots. The JSON
// form is the model every other format is rendered from; its keys are stable and documented in
// docs/metrics.md.
#pragma once

#include <array>
#include <cstdint>
#include <functional>
#include <optional>
#include <string>

#include "trocar/metrics/json.h"
#include "trocar/metrics/store.h"

namespace trocar::metrics {

enum class ReportFormat { Text, Json, Csv, Html };

/// "text", "json", "csv", "html" -> format; nullopt for anything else.
std::optional<ReportFormat> parse_report_format(const std::string& name);

/// A rendered still of the workspace that the session page draws the tool path over. It is made
/// above this library (metrics has no renderer; the app renders it with the viewer) and handed in
/// with the projection that put the scene on it: [u, v, w] = world_to_pixel (row-major 3x4) times
/// [x, y, z, 1] (world, m), pixel = (u / w, v / w), x from the left, y from the top. An
/// orthographic view has the last row (0, 0, 0, 1).
struct SceneStill {
  std::string png;              // the PNG file's bytes
  int width = 0, height = 0;    // pixels
  std::array<double, 12> world_to_pixel{};
  std::string caption;          // what the image shows, e.g. "the drill at rest (t = 0 s)"
};

/// What the session page asks a still for.
struct StillRequest {
  enum class View {
    Above,  // orthographic, looking down -z (z is up), +x to the right, +y up in the image
    Scope,  // the scenario's laparoscope camera (perspective)
  };
  View view = View::Above;
  std::array<double, 3> centre{};          // m, centre of the window shown (Above)
  double width_m = 0.1, height_m = 0.075;  // m, extent of the window shown (Above)
  int width = 480, height = 360;           // pixels
};

/// Renders a still of the session's scenario; an error is shown on the page and the path is drawn
/// on plain axes instead.
using StillProvider = std::function<Result<SceneStill>(const SessionInfo& session, const StillRequest& request)>;

struct ReportRequest {
  std::optional<std::int64_t> session;  // a session report
  std::optional<std::string> trainee;   // a trainee report (when no session is given)
  ReportFormat format = ReportFormat::Text;
  StillProvider stills;                 // session HTML: the scene under the path (unset: none)
  std::string no_stills_reason;         // shown on the page when `stills` is unset
};

/// The report model (the JSON output). Session, trainee, or cohort (neither given).
Result<json::Value> report_model(Store& store, const ReportRequest& request);

/// The rendered report in the requested format.
Result<std::string> make_report(Store& store, const ReportRequest& request);

/// ISO 8601 UTC text of a unix time, e.g. "2026-12-13T18:30:05Z".
std::string iso_utc(double unix_s);

}  // namespace trocar::metrics
