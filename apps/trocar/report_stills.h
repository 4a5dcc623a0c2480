// `trocar report`: the renderer of the session page's scene stills (report_stills.cpp, built with
// the viewer). Null in builds without it; the page then draws the path on plain axes.
#pragma once

#include <string>

#include "trocar/metrics/report.h"

namespace trocar::app {

/// Makes a still provider for the session page: `scene` is the scenario file (empty: found by the
/// session's scenario name under DATA/scenarios), `data` the data folder (empty: found upwards from
/// the working directory, else $TROCAR_DATA_DIR).
using ReportStillsFn = metrics::StillProvider (*)(const std::string& scene, const std::string& data);
ReportStillsFn& report_stills();

}  // namespace trocar::app
