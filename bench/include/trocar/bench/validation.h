// Validation cases of `trocar validate`: the dissertation's checks and experiments, each a function
// that appends result rows. The accuracy study (`trocar bench accuracy`) calls the same functions
// for the cases it shares, so both report the same numbers from one code path.
#pragma once

#include <string>
#include <vector>

namespace trocar::bench {

struct ValidationRow {
  std::string case_name;    // stable, documented (e.g. "appendix-a-central-load")
  std::string scheme;       // scheme_name() or a model name ("naive", "wang-ch6", ...)
  std::string quantity;     // what was measured, with units (e.g. "F/d N/m")
  double measured = 0.0;
  double reference = 0.0;
  double error = 0.0;       // relative error as a fraction: |measured - reference| / |reference|
  double tolerance = 0.0;   // fraction; rows with `checked` must meet it
  bool checked = true;      // true: a validation check (fails the command); false: reported only
  bool pass = true;
  std::string note;
};

/// Fills error and pass from measured, reference, tolerance (pass is true for unchecked rows).
ValidationRow make_row(std::string case_name, std::string scheme, std::string quantity,
                       double measured, double reference, double tolerance, bool checked = true,
                       std::string note = {});

using ValidationFn = void (*)(std::vector<ValidationRow>& out);

struct ValidationCase {
  const char* name;         // stable case name
  const char* description;  // one line
  ValidationFn run;
  bool slow = false;        // excluded from the quick set used by tests
};

void register_validation_case(const ValidationCase& c);
/// All registered cases, sorted by name.
const std::vector<ValidationCase>& validation_cases();
const ValidationCase* find_validation_case(const std::string& name);

struct ValidationCaseRegistration {
  explicit ValidationCaseRegistration(const ValidationCase& c) { register_validation_case(c); }
};

}  // namespace trocar::bench
