// Private: the HTML renderer of report models (report_html.cpp).
#pragma once

#include <string>

#include "trocar/metrics/json.h"
#include "trocar/metrics/store.h"

namespace trocar::metrics::detail {

/// A self-contained HTML page (inline CSS and SVG, no scripts, no external resources).
Result<std::string> html_report(Store& store, const json::Value& model);

}  // namespace trocar::metrics::detail
