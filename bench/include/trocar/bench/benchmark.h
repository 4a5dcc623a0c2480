// Benchmarks of `trocar bench NAME ...`. Each registers itself from its own file:
//   static trocar::bench::BenchmarkRegistration reg{{"kernel", "spring force pass", usage, &run}};
// run() receives the arguments after the benchmark name and returns an exit code (2 = usage).
#pragma once

#include <string>
#include <vector>

namespace trocar::bench {

using BenchmarkFn = int (*)(const std::vector<std::string>& args);

struct Benchmark {
  const char* name;
  const char* summary;
  const char* usage;
  BenchmarkFn run;
};

void register_benchmark(const Benchmark& b);
const std::vector<Benchmark>& benchmarks();  // sorted by name

struct BenchmarkRegistration {
  explicit BenchmarkRegistration(const Benchmark& b) { register_benchmark(b); }
};

}  // namespace trocar::bench
