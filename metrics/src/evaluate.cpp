// evaluate_session: stored samples -> metrics -> score, all from the session's own settings.
#include "trocar/metrics/evaluate.h"

#include "trocar/metrics/metrics.h"

namespace trocar::metrics {

Result<ScoreResult> evaluate_session(Store& store, std::int64_t session) {
  auto info = store.session(session);
  if (!info) return info.error();
  const std::string where = "session " + std::to_string(session);
  auto settings_json = json::parse(info->metric_settings_json, where + " metric settings");
  if (!settings_json) return settings_json.error();
  auto settings = settings_from_json(*settings_json);
  if (!settings) return settings.error();
  auto rules_json = json::parse(info->scoring_rules_json, where + " scoring rules");
  if (!rules_json) return rules_json.error();
  auto rules = rules_from_json(*rules_json, where + " scoring rules");
  if (!rules) return rules.error();

  auto data = store.session_data(session);
  if (!data) return data.error();
  std::vector<MetricValue> values = compute_metrics(*data, *settings);
  // scenario metrics (from Lua) are stored already; they take part in scoring too
  auto stored = store.metrics(session);
  if (!stored) return stored.error();
  for (const auto& m : *stored)
    if (m.source == "scenario") values.push_back(m);

  // progress of an unfinished session: the fraction of its steps completed
  double progress = 1.0;
  if (!data->steps.empty()) {
    int done = 0;
    for (const auto& st : data->steps) done += st.completed ? 1 : 0;
    progress = static_cast<double>(done) / static_cast<double>(data->steps.size());
  } else if (info->outcome != "completed") {
    progress = 0.0;
  }
  const ScoreResult score = score_session(*rules, values, data->events, info->duration_s, info->outcome, progress);
  if (auto r = store.begin_transaction(); !r) return r.error();
  auto body = [&]() -> Result<void> {
    if (auto r = store.put_metrics(session, values); !r) return r;
    if (auto r = store.put_score(session, score); !r) return r;
    return store.commit();
  };
  if (auto r = body(); !r) {
    (void)store.rollback();
    return r.error();
  }
  return score;
}

}  // namespace trocar::metrics
