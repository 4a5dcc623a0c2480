// derive_benchmarks(): each metric's median and spread from completed expert sessions, with the
// known answers: spread = max(1.4826 x MAD, 5 % of |median|), and for force metrics at least 5 %
// of the published expert level (0.13 N peak, 0.045 N mean/RMS; Horeman et al. 2010).
#include <catch2/catch.hpp>

#include <string>
#include <vector>

#include "trocar/session/cohort.h"

using namespace trocar::session;

namespace {
const Benchmark* find(const BenchmarkSet& b, const std::string& key) {
  for (const Benchmark& m : b.metrics)
    if (m.key == key) return &m;
  return nullptr;
}
}  // namespace

TEST_CASE("benchmarks: median, robust spread and the force floor have their known values", "[session][assess]") {
  std::vector<CohortSession> experts;
  const double time[] = {10, 11, 12, 13, 14};      // s: median 12, MAD 1 -> 1.4826
  const double force[] = {0.008, 0.009, 0.010, 0.011, 0.012};  // N: MAD 0.001, 5 % 0.0005 -> floor
  for (int i = 0; i < 5; ++i) {
    CohortSession s;
    s.outcome = "completed";
    s.seed = static_cast<std::uint64_t>(i + 1);
    s.metrics["total_time"] = time[i];
    s.metrics["force_peak@grasper"] = force[i];
    s.metrics["force_rms@grasper"] = force[i];
    experts.push_back(s);
  }
  CohortSession unfinished;  // never counts
  unfinished.outcome = "failed";
  unfinished.metrics["total_time"] = 1000;
  experts.push_back(unfinished);
  const BenchmarkSet b = derive_benchmarks(experts);
  CHECK(b.completed == 5);
  const Benchmark* t = find(b, "total_time");
  REQUIRE(t != nullptr);
  CHECK(t->median == Approx(12.0));
  CHECK(t->spread == Approx(1.4826));
  const Benchmark* fp = find(b, "force_peak@grasper");
  REQUIRE(fp != nullptr);
  CHECK(fp->median == Approx(0.010));
  CHECK(fp->spread == Approx(0.13));
  const Benchmark* fr = find(b, "force_rms@grasper");
  REQUIRE(fr != nullptr);
  CHECK(fr->spread == Approx(0.045));
}
