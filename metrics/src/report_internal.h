// Private: the parts of the report models and renderers (report*.cpp).
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "trocar/metrics/json.h"
#include "trocar/metrics/report.h"
#include "trocar/metrics/store.h"

namespace trocar::metrics::detail {

/// Size of the plain tool-path plots on the session page (pixels); their equal-aspect windows in
/// the model are computed for this size.
constexpr int kPathPlotWidth = 360, kPathPlotHeight = 300;

/// One trainee's progress on one scenario from that trainee's sessions of it (time order): the
/// per-metric learning curves against the expert band and proficiency level, the z-scores and the
/// attempts to proficiency (docs/metrics.md §8). Keys are added to `curve` (a learning_curves
/// entry that already holds the total score's points).
Result<void> add_progress(Store& store, const std::vector<const SessionInfo*>& sessions, json::Value& curve);

/// Proficiency-based progression: the 1-based attempt on which the trainee has been at
/// proficiency on `consecutive` attempts in a row for the first time; nullopt if never.
std::optional<int> attempts_to_proficiency(const std::vector<bool>& proficient, int consecutive = 2);

/// The session's tool paths: per-instrument bounds and the equal-aspect windows of the views from
/// above (x-y), the front (x-z) and the side (y-z), each scaled to the path.
json::Value path_model(const SessionInfo& info, const std::vector<ToolSample>& samples);

/// A self-contained HTML page (inline CSS and SVG, no scripts, no external resources).
Result<std::string> html_report(Store& store, const json::Value& model, const ReportRequest& request);

/// Page head with the shared style sheet, and numbers and text for HTML.
std::string page_head(const std::string& title);
std::string html_num(const json::Value& v, int decimals = 3);
std::string html_text(const json::Value& v);
extern const char* const kSeriesColors[8];

/// The trainee and cohort pages (report_html_progress.cpp).
std::string trainee_html(const json::Value& model);
std::string cohort_html(const json::Value& model);

/// Text and CSV renderings of a model (report_text.cpp).
std::string text_report(const json::Value& model);
std::string csv_report(const json::Value& model);

}  // namespace trocar::metrics::detail
