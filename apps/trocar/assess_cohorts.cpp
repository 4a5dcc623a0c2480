// Shared by `trocar proficiency` and `trocar report --validity`.
#include "assess_cohorts.h"

#include "trocar/lua/scenario.h"

namespace trocar::app {

std::vector<session::MetricSpec> scored_metric_specs(const std::string& scenario_path, const std::string& data_root,
                                                     std::string* scenario_name, std::string* scenario_version,
                                                     std::string* error) {
  std::vector<session::MetricSpec> out;
  lua::LoadOptions lo;
  lo.data_root = data_root;
  lua::LoadResult loaded = lua::load_scenario(scenario_path, lo);
  if (!loaded.ok()) {
    if (error) *error = loaded.problems.empty() ? scenario_path + ": cannot load" : loaded.problems.front().text();
    return out;
  }
  const lua::Scenario& s = *loaded.scenario;
  if (scenario_name) *scenario_name = s.info.name;
  if (scenario_version) *scenario_version = s.info.version;
  for (const lua::MetricRuleDef& m : s.scoring.metrics)
    out.push_back({session::metric_key(m.metric, m.instrument), m.label, m.higher_is_better});
  return out;
}

}  // namespace trocar::app
