// Registries of benchmarks and validation cases (filled at static-initialisation time).
#include <algorithm>
#include <cmath>
#include <cstring>

#include "trocar/bench/benchmark.h"
#include "trocar/bench/stress.h"
#include "trocar/bench/validation.h"

namespace trocar::bench {

namespace {
std::vector<Benchmark>& bench_table() {
  static std::vector<Benchmark> t;
  return t;
}
std::vector<ValidationCase>& case_table() {
  static std::vector<ValidationCase> t;
  return t;
}
std::vector<StressCase>& stress_table() {
  static std::vector<StressCase> t;
  return t;
}
}  // namespace

void register_stress_case(const StressCase& c) { stress_table().push_back(c); }

const std::vector<StressCase>& stress_cases() {
  auto& t = stress_table();
  std::sort(t.begin(), t.end(),
            [](const StressCase& a, const StressCase& b) { return std::strcmp(a.name, b.name) < 0; });
  return t;
}

const StressCase* find_stress_case(const std::string& name) {
  for (const auto& c : stress_cases())
    if (name == c.name) return &c;
  return nullptr;
}

void register_benchmark(const Benchmark& b) { bench_table().push_back(b); }

const std::vector<Benchmark>& benchmarks() {
  auto& t = bench_table();
  std::sort(t.begin(), t.end(),
            [](const Benchmark& a, const Benchmark& b) { return std::strcmp(a.name, b.name) < 0; });
  return t;
}

void register_validation_case(const ValidationCase& c) { case_table().push_back(c); }

const std::vector<ValidationCase>& validation_cases() {
  auto& t = case_table();
  std::sort(t.begin(), t.end(), [](const ValidationCase& a, const ValidationCase& b) {
    return std::strcmp(a.name, b.name) < 0;
  });
  return t;
}

const ValidationCase* find_validation_case(const std::string& name) {
  for (const auto& c : validation_cases())
    if (name == c.name) return &c;
  return nullptr;
}

ValidationRow make_row(std::string case_name, std::string scheme, std::string quantity,
                       double measured, double reference, double tolerance, bool checked,
                       std::string note) {
  ValidationRow r;
  r.case_name = std::move(case_name);
  r.scheme = std::move(scheme);
  r.quantity = std::move(quantity);
  r.measured = measured;
  r.reference = reference;
  const double scale = std::abs(reference) > 0.0 ? std::abs(reference) : 1.0;
  r.error = std::abs(measured - reference) / scale;
  r.tolerance = tolerance;
  r.checked = checked;
  r.pass = !checked || (std::isfinite(r.error) && r.error <= tolerance);
  r.note = std::move(note);
  return r;
}

}  // namespace trocar::bench
