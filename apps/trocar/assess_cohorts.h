// Shared by `trocar proficiency` and `trocar report --validity`: cohort runs from the command line.
#pragma once

#include <string>
#include <vector>

#include "trocar/session/cohort.h"

namespace trocar::app {

/// The scenario's scored metrics as cohort keys (label, direction); empty if it cannot be loaded.
std::vector<session::MetricSpec> scored_metric_specs(const std::string& scenario_path, const std::string& data_root,
                                                     std::string* scenario_name, std::string* scenario_version,
                                                     std::string* error);

}  // namespace trocar::app
