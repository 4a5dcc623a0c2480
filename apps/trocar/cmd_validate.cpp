// trocar validate [--case NAME] [--json] [--quick]: runs the dissertation's validation cases and
// paper experiments (bench/include/trocar/bench/validation.h) and prints one row per measured
// quantity. Exit 0 if every checked row passes, 1 if one fails, 2 on usage errors.
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "args.h"
#include "command.h"
#include "json_text.h"

#include "trocar/bench/validation.h"

namespace trocar::app {
namespace {


int run_validate(const std::vector<std::string>& argv) {
  Args args("validate", {"--json", "--quick", "--help", "--list"}, {"--case"});
  if (!args.parse(argv)) return usage_error("validate", args.error());
  if (args.help()) {
    std::printf(
        "usage: trocar validate [--case NAME] [--json] [--quick] [--list]\n"
        "  runs the validation cases of the dissertation (Wang 2005) and the paper's experiments\n"
        "  --case NAME  run one case (see --list)\n"
        "  --json       print a JSON array of rows instead of the table\n"
        "  --quick      skip the slow cases (paper experiments)\n"
        "  --list       list the cases\n"
        "exit status: 0 all checked rows pass, 1 a checked row fails, 2 usage error\n");
    return kExitOk;
  }
  if (!args.positional().empty())
    return usage_error("validate", "unexpected argument '" + args.positional()[0] + "'");
  using trocar::bench::ValidationCase;
  using trocar::bench::ValidationRow;
  const auto& cases = trocar::bench::validation_cases();
  if (args.has("--list")) {
    for (const auto& c : cases)
      std::printf("  %-26s %s%s\n", c.name, c.description, c.slow ? " [slow]" : "");
    return kExitOk;
  }
  std::vector<const ValidationCase*> todo;
  if (auto name = args.get("--case")) {
    const ValidationCase* c = trocar::bench::find_validation_case(*name);
    if (!c) {
      std::string known;
      for (const auto& k : cases) known += std::string("\n  ") + k.name;
      return usage_error("validate", "unknown case '" + *name + "'; cases:" + known);
    }
    todo.push_back(c);
  } else {
    for (const auto& c : cases)
      if (!(args.has("--quick") && c.slow)) todo.push_back(&c);
  }
  const bool json = args.has("--json");
  std::vector<ValidationRow> rows;
  for (const ValidationCase* c : todo) {
    std::fprintf(stderr, "validate: running %s ...\n", c->name);
    const size_t before = rows.size();
    c->run(rows);
    if (rows.size() == before) {  // a case that measures nothing is a failure, not a pass
      rows.push_back(trocar::bench::make_row(c->name, "-", "no rows produced", 0, 0, 0, true,
                                             "case produced no result"));
      rows.back().pass = false;
    }
  }
  bool all_pass = true;
  for (const auto& r : rows) all_pass = all_pass && (r.pass || !r.checked);
  if (json) {
    std::printf("[\n");
    for (size_t i = 0; i < rows.size(); ++i) {
      const auto& r = rows[i];
      std::printf(
          "  {\"case\": \"%s\", \"scheme\": \"%s\", \"quantity\": \"%s\", \"measured\": %s, "
          "\"reference\": %s, \"error\": %s, \"tolerance\": %s, \"checked\": %s, \"pass\": %s, "
          "\"note\": \"%s\"}%s\n",
          json_escape(r.case_name).c_str(), json_escape(r.scheme).c_str(),
          json_escape(r.quantity).c_str(), json_number(r.measured).c_str(),
          json_number(r.reference).c_str(), json_number(r.error).c_str(),
          r.checked ? json_number(r.tolerance).c_str() : "null", r.checked ? "true" : "false",
          r.pass ? "true" : "false", json_escape(r.note).c_str(), i + 1 < rows.size() ? "," : "");
    }
    std::printf("]\n");
  } else {
    std::printf("%-24s %-20s %-36s %13s %13s %10s %9s %-5s %s\n", "case", "scheme", "quantity",
                "measured", "reference", "error", "tolerance", "pass", "note");
    for (const auto& r : rows) {
      char tol[16];
      if (r.checked)
        std::snprintf(tol, sizeof tol, "%.2g", r.tolerance);
      else
        std::snprintf(tol, sizeof tol, "-");
      std::printf("%-24s %-20s %-36s %13.6g %13.6g %10.3g %9s %-5s %s\n", r.case_name.c_str(),
                  r.scheme.c_str(), r.quantity.c_str(), r.measured, r.reference, r.error, tol,
                  r.checked ? (r.pass ? "yes" : "NO") : "(rep)", r.note.c_str());
    }
    int failed = 0, checked = 0;
    for (const auto& r : rows) {
      checked += r.checked ? 1 : 0;
      failed += (r.checked && !r.pass) ? 1 : 0;
    }
    std::printf("\n%zu rows, %d checked, %d failed\n", rows.size(), checked, failed);
  }
  return all_pass ? kExitOk : kExitFailure;
}

CommandRegistration reg{"validate", "run the dissertation's validation cases and experiments",
                        "usage: trocar validate [--case NAME] [--json] [--quick] [--list]",
                        &run_validate};

}  // namespace
}  // namespace trocar::app
