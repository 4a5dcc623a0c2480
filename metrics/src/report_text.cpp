// Text and CSV renderings of the report models (report.cpp). The CSV carries the same data as the
// HTML page: per-metric learning curves with z-scores and expert levels, attempts to proficiency.
#include <cstdio>
#include <initializer_list>

#include "report_internal.h"
#include "trocar/text_escape.h"

namespace trocar::metrics::detail {

using json::Value;

namespace {

std::string num(const Value& v, int decimals = 3) {
  if (!v.is_number()) return "-";
  char buf[48];
  std::snprintf(buf, sizeof buf, "%.*f", decimals, v.as_number());
  return buf;
}

std::string pad(const std::string& s, std::size_t w) { return s.size() >= w ? s + " " : s + std::string(w - s.size(), ' '); }

std::string text_report_impl(const Value& m) {
  std::string o;
  const std::string kind = m["report"].as_string();
  if (kind == "session") {
    const Value& s = m["session"];
    o += "Session " + num(s["id"], 0) + ": " + s["trainee"].as_string() + " / " + s["scenario"].as_string() + " " +
         s["scenario_version"].as_string() + "\n";
    o += "  started   " + s["start_utc"].as_string() + ", duration " + num(s["duration_s"], 1) + " s, device " +
         s["device"].as_string() + ", engine " + s["engine_version"].as_string() + "\n";
    o += "  outcome   " + s["outcome"].as_string();
    // stored reasons are one line each: a newline or escape in one is shown escaped, so a reason
    // cannot fake further report lines (docs/security.md)
    if (!s["abort_reason"].as_string().empty()) o += " (" + escape_control(s["abort_reason"].as_string()) + ")";
    o += "\n";
    const Value& sc = m["score"];
    if (sc.is_object()) {
      o += "  score     " + num(sc["score"], 1) + " / 100, " + (sc["passed"].as_bool() ? "PASS" : "FAIL");
      if (sc["critical_failure"].as_bool()) o += " (critical error: " + escape_control(sc["critical_reason"].as_string()) + ")";
      if (sc["fls_raw"].is_number()) o += "; FLS-style " + num(sc["fls_raw"], 1) + " s (" + num(sc["fls_normalized"], 1) + ")";
      o += "\n";
    } else {
      o += "  score     not scored\n";
    }
    if (!m["steps"].items().empty()) {
      o += "\nSteps\n";
      for (const auto& st : m["steps"].items())
        o += "  " + pad(st["name"].as_string(), 32) + pad(num(st["duration_s"], 1) + " s", 12) +
             (st["completed"].as_bool() ? "done" : "not completed") + "\n";
    }
    o += "\nMetrics                                         value        unit    benchmark  score\n";
    for (const auto& x : m["metrics"].items()) {
      o += "  " + pad(x["name"].as_string() + " [" + x["instrument_name"].as_string() + "]", 46) + pad(num(x["value"], 4), 13) +
           pad(x["unit"].as_string(), 8) + pad(num(x["benchmark"], 3), 11) + num(x["score"], 0) + "\n";
    }
    o += "\nEvents (" + std::to_string(m["events"].items().size()) + ")\n";
    for (const auto& e : m["events"].items())
      o += "  " + pad(num(e["t"], 3) + " s", 12) + pad(e["type"].as_string(), 24) + e["payload"].dump() + "\n";
  } else if (kind == "trainee") {
    o += "Trainee " + m["trainee"].as_string() + ": " + std::to_string(m["sessions"].items().size()) + " sessions\n\n";
    o += "  id     started               scenario              outcome    duration  score\n";
    for (const auto& s : m["sessions"].items())
      o += "  " + pad(num(s["id"], 0), 7) + pad(s["start_utc"].as_string(), 22) + pad(s["scenario"].as_string(), 22) +
           pad(s["outcome"].as_string(), 11) + pad(num(s["duration_s"], 1) + " s", 10) + num(s["score"], 1) + "\n";
    o += "\nLearning curves\n";
    for (const auto& c : m["learning_curves"].items()) {
      o += "  " + pad(c["scenario"].as_string(), 22) + "first " + num(c["first_score"], 1) + ", last " +
           num(c["last_score"], 1) + ", best " + num(c["best_score"], 1) + ":";
      for (const auto& p : c["points"].items()) {
        o += ' ';
        o += num(p["score"], 0);
      }
      o += "\n";
      const Value& prof = c["proficiency"];
      o += "    attempts to proficiency: " +
           (prof["attempts_to_proficiency"].is_number() ? num(prof["attempts_to_proficiency"], 0) + " (session " +
                                                              num(prof["reached_at_session"], 0) + ")"
                                                        : std::string("not yet")) +
           " of " + num(c["attempts"], 0) + " attempts (every weighted metric at expert level on 2 consecutive attempts)\n";
      if (!c["note"].as_string().empty()) o += "    note: " + c["note"].as_string() + "\n";
      if (c["metrics"].items().empty()) continue;
      o += "    z-scores against the expert cohort (> 0 worse than the median; * = at expert level)\n";
      o += "    " + pad("metric", 40) + pad("unit", 7) + pad("level", 11);
      for (const auto& a : c["attempt_list"].items()) {
        std::string head(1, '#');  // (built in two steps: GCC 12 warns falsely on "#" + string)
        head += num(a["attempt"], 0);
        o += pad(head, 9);
      }
      o += "\n";
      for (const auto& x : c["metrics"].items()) {
        o += "    " + pad(x["key"].as_string(), 40) + pad(x["unit"].as_string(), 7) + pad(num(x["proficiency_level"], 4), 11);
        for (const auto& p : x["points"].items())
          o += pad((p["z"].is_number() ? num(p["z"], 2) : num(p["value"], 3)) + (p["expert_level"].as_bool() ? "*" : ""), 9);
        o += "\n";
      }
    }
  } else {
    o += "Cohort\n";
    for (const auto& sc : m["scenarios"].items()) {
      o += "\n" + sc["scenario"].as_string() + "\n";
      o += "  trainee               sessions completed passed  best   last   mean   best time  to proficiency\n";
      for (const auto& r : sc["trainees"].items())
        o += "  " + pad(r["trainee"].as_string(), 22) + pad(num(r["sessions"], 0), 9) + pad(num(r["completed"], 0), 10) +
             pad(num(r["passed"], 0), 7) + pad(num(r["best_score"], 1), 7) + pad(num(r["last_score"], 1), 7) +
             pad(num(r["mean_score"], 1), 7) + pad(num(r["best_time_s"], 1) + " s", 11) +
             (r["attempts_to_proficiency"].is_number() ? num(r["attempts_to_proficiency"], 0) + " attempts"
                                                       : std::string("not yet")) +
             "\n";
    }
  }
  return o;
}

std::string csv_field(const Value& v) {
  std::string s = v.is_string() ? v.as_string() : v.is_null() ? "" : v.dump();
  // a stored name that a spreadsheet would run as a formula is quoted as text (OWASP CSV injection)
  if (v.is_string() && !s.empty() && std::string("=+-@\t\r").find(s[0]) != std::string::npos) s = "'" + s;
  if (s.find_first_of(",\"\n") == std::string::npos) return s;
  std::string q = "\"";
  for (char c : s) {
    if (c == '"') q += '"';
    q += c;
  }
  return q + "\"";
}

std::string csv_report_impl(const Value& m) {
  std::string o;
  auto row = [&](std::initializer_list<Value> fields) {
    bool first = true;
    for (const auto& f : fields) {
      if (!first) o += ',';
      o += csv_field(f);
      first = false;
    }
    o += '\n';
  };
  const std::string kind = m["report"].as_string();
  if (kind == "session") {
    const std::string id = num(m["session"]["id"], 0);
    row({"session", "kind", "name", "instrument", "value", "unit", "benchmark", "tolerance", "weight", "score", "spread",
         "z", "expert_level"});
    for (const auto& st : m["steps"].items())
      row({id, "step", st["name"], Value(), st["duration_s"], "s", Value(), Value(), Value(), Value(), Value(), Value(),
           Value()});
    for (const auto& x : m["metrics"].items())
      row({id, "metric", x["name"], x["instrument_name"], x["value"], x["unit"], x["benchmark"], x["tolerance"], x["weight"],
           x["score"], x["spread"], x["z"], x["expert_level"]});
    if (m["score"].is_object())
      row({id, "score", "total", Value(), m["score"]["score"], "0-100", Value(), Value(), Value(), m["score"]["score"],
           Value(), Value(), Value()});
  } else if (kind == "trainee") {
    // one row per attempt and quantity: kind "total" (the score), "metric" (a learning-curve point
    // with its z-score and expert level) and "proficiency" (attempts to proficiency, empty = not yet)
    row({"trainee", "scenario", "kind", "attempt", "session", "start_utc", "outcome", "metric", "instrument", "unit",
         "value", "z", "expert_level", "expert_median", "expert_spread", "proficiency_level", "score", "passed",
         "proficient"});
    for (const auto& c : m["learning_curves"].items()) {
      for (const auto& a : c["attempt_list"].items())
        row({m["trainee"], c["scenario"], "total", a["attempt"], a["session"], a["start_utc"], a["outcome"], "score",
             Value(), "0-100", a["score"], Value(), a["all_metrics_at_expert_level"], Value(), Value(), c["pass_score"],
             a["score"], a["passed"], a["proficient"]});
      const auto& attempts = c["attempt_list"].items();
      for (const auto& x : c["metrics"].items())
        for (const auto& p : x["points"].items()) {
          const auto k = static_cast<std::size_t>(p["attempt"].as_number(1) - 1);
          const Value none;
          const Value& a = k < attempts.size() ? attempts[k] : none;
          row({m["trainee"], c["scenario"], "metric", p["attempt"], p["session"], a["start_utc"], a["outcome"], x["metric"],
               x["instrument_name"], x["unit"], p["value"], p["z"], p["expert_level"], x["expert_median"],
               x["expert_spread"], x["proficiency_level"], p["score"], Value(), Value()});
        }
      const Value& prof = c["proficiency"];
      row({m["trainee"], c["scenario"], "proficiency", prof["attempts_to_proficiency"], prof["reached_at_session"],
           Value(), prof["status"], Value(), Value(), Value(), Value(), Value(), Value(), Value(), Value(), Value(), Value(),
           Value(), prof["status"].as_string() == "proficient"});
    }
  } else {
    row({"scenario", "trainee", "sessions", "completed", "passed", "best_score", "last_score", "mean_score", "best_time_s",
         "attempts", "attempts_to_proficiency", "pass_score"});
    for (const auto& sc : m["scenarios"].items())
      for (const auto& r : sc["trainees"].items())
        row({sc["scenario"], r["trainee"], r["sessions"], r["completed"], r["passed"], r["best_score"], r["last_score"],
             r["mean_score"], r["best_time_s"], r["attempts"], r["attempts_to_proficiency"], sc["pass_score"]});
  }
  return o;
}

}  // namespace

std::string text_report(const Value& model) { return text_report_impl(model); }
std::string csv_report(const Value& model) { return csv_report_impl(model); }

}  // namespace trocar::metrics::detail
