// Fuzz target: the JSON parser (metrics/src/json.cpp) and the scoring-rules and metric-settings
// readers on top of it (metrics/src/scoring.cpp, metric_compute.cpp), as a stored session's
// scoring_rules / metric_settings columns reach them; accepted rules are written back and re-read.
#include <cstddef>
#include <cstdint>
#include <string>

#include "trocar/metrics/json.h"
#include "trocar/metrics/metrics.h"
#include "trocar/metrics/scoring.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace trocar::metrics;
  const std::string text(reinterpret_cast<const char*>(data), size);
  auto v = json::parse(text, "fuzz.json");
  if (!v.ok()) return 0;
  (void)v->dump();
  (void)settings_from_json(v.value());
  auto rules = rules_from_json(v.value(), "fuzz.json");
  if (!rules.ok()) return 0;
  const std::string again = to_json(rules.value()).dump();
  auto back = json::parse(again, "again");
  if (!back.ok() || !rules_from_json(back.value(), "again").ok()) __builtin_trap();
  return 0;
}
