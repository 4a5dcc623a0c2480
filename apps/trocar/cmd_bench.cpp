// trocar bench NAME ...: runs one registered benchmark (bench/include/trocar/bench/benchmark.h).
#include <cstdio>
#include <string>
#include <vector>

#include "args.h"
#include "command.h"

#include "trocar/bench/benchmark.h"

namespace trocar::app {
namespace {

int run_bench(const std::vector<std::string>& args) {
  const auto& list = trocar::bench::benchmarks();
  if (args.empty() || args[0] == "--list") {
    std::printf("usage: trocar bench <name> [options]\n\nbenchmarks:\n");
    for (const auto& b : list) std::printf("  %-10s %s\n", b.name, b.summary);
    return args.empty() ? kExitUsage : kExitOk;
  }
  for (const auto& b : list) {
    if (args[0] == b.name) {
      std::vector<std::string> rest(args.begin() + 1, args.end());
      for (const auto& a : rest) {
        if (a == "--help" || a == "-h") {
          std::printf("%s\n", b.usage);
          return kExitOk;
        }
      }
      return b.run(rest);
    }
  }
  return usage_error("bench", "unknown benchmark '" + args[0] + "' (see 'trocar bench --list')");
}

CommandRegistration reg{"bench", "run a benchmark (kernel, haptics, accuracy, ...)",
                        "usage: trocar bench <name> [options]\n"
                        "       trocar bench --list      list the benchmarks\n"
                        "       trocar bench <name> --help",
                        &run_bench};

}  // namespace
}  // namespace trocar::app
