// metrics_kill_helper DB: records a two-instrument session at 1 kHz (paced by the wall clock) until
// it is killed. Every 10 ms it prints the session time of the last sample it pushed, so the parent
// test knows what the recorder had been given when it sent SIGKILL. Exits by itself after 30 s.
#include <chrono>
#include <cstdio>
#include <thread>

#include "trocar/metrics/recorder.h"

int main(int argc, char** argv) {
  using namespace trocar::metrics;
  using clock = std::chrono::steady_clock;
  if (argc != 2) {
    std::fprintf(stderr, "usage: metrics_kill_helper DB\n");
    return 2;
  }
  SessionDef def;
  def.trainee = "killed";
  def.scenario = "kill_test";
  def.device = "synthetic";
  def.instruments = {"left", "right"};
  auto rec = Recorder::start(argv[1], def);
  if (!rec) {
    std::fprintf(stderr, "%s\n", rec.error().message().c_str());
    return 1;
  }
  Recorder& r = **rec;
  std::printf("session %lld\n", static_cast<long long>(r.session_id()));
  std::fflush(stdout);
  const auto start = clock::now();
  for (long i = 0; i < 30000; ++i) {
    // sample i belongs to t = i ms; wait for the wall clock to get there
    std::this_thread::sleep_until(start + std::chrono::microseconds(1000 * i));
    const double t = 0.001 * static_cast<double>(i);
    for (int k = 0; k < 2; ++k) {
      ToolSample s;
      s.t = t;
      s.instrument = static_cast<std::uint8_t>(k);
      s.pos[0] = static_cast<float>(0.01 * t);
      s.pos[1] = static_cast<float>(k);
      r.push_sample(s);
    }
    if (i % 100 == 0) r.push_event(make_event(t, "tick"));
    if (i % 10 == 0) {
      std::printf("t %.3f\n", t);
      std::fflush(stdout);
    }
  }
  return r.finish("completed").ok() ? 0 : 1;
}
