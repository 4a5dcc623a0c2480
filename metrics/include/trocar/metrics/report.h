// Reports for educators: one session, one trainee's learning curve, or the cohort, as text, JSON,
// CSV or a self-contained HTML page with inline SVG plots. The JSON form is the model every other
// format is rendered from; its keys are stable and documented in docs/metrics.md.
#pragma once

#include <cstdint>
#include <optional>
#include <string>

#include "trocar/metrics/json.h"
#include "trocar/metrics/store.h"

namespace trocar::metrics {

enum class ReportFormat { Text, Json, Csv, Html };

/// "text", "json", "csv", "html" -> format; nullopt for anything else.
std::optional<ReportFormat> parse_report_format(const std::string& name);

struct ReportRequest {
  std::optional<std::int64_t> session;  // a session report
  std::optional<std::string> trainee;   // a trainee report (when no session is given)
  ReportFormat format = ReportFormat::Text;
};

/// The report model (the JSON output). Session, trainee, or cohort (neither given).
Result<json::Value> report_model(Store& store, const ReportRequest& request);

/// The rendered report in the requested format.
Result<std::string> make_report(Store& store, const ReportRequest& request);

/// ISO 8601 UTC text of a unix time, e.g. "2026-12-13T18:30:05Z".
std::string iso_utc(double unix_s);

}  // namespace trocar::metrics
