// The real-time thread wrapper: starts and stops cleanly many times, moves models and readings
// through the lock-free exchanges, and the Seqlock never hands out a torn value.
#include <catch2/catch.hpp>

#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <limits>
#include <string>
#include <thread>

#include "trocar/haptics/haptic_loop.h"
#include "trocar/haptics/scripted_device.h"
#include "trocar/haptics/seqlock.h"

using namespace trocar;
using namespace trocar::haptics;

namespace {

// Counts calls; forces are checked finite and within limits.
class CountingDevice final : public Device {
 public:
  const char* name() const override { return "counting"; }
  DeviceLimits limits() const override { return {}; }
  DeviceStatus read(double now, DeviceInput* out) override {
    reads.fetch_add(1);
    *out = DeviceInput{};
    out->time = now;
    out->position = {0.001 * now, 0.0, 0.0};
    return DeviceStatus::kOk;
  }
  DeviceStatus write(const DeviceOutput& o) override {
    writes.fetch_add(1);
    if (!is_finite(o.force) || norm(o.force) > limits().max_force * (1 + 1e-12)) bad.fetch_add(1);
    last_force_z.store(o.force.z);
    return DeviceStatus::kOk;
  }
  std::atomic<std::uint64_t> reads{0}, writes{0}, bad{0};
  std::atomic<double> last_force_z{0.0};
};

struct Logged {
  std::atomic<int> lines{0};
  std::atomic<bool> mentions_fifo{false};
};

void quiet_log(void* user, const char* msg) {
  auto* l = static_cast<Logged*>(user);
  l->lines.fetch_add(1);
  if (std::string(msg).find("SCHED_FIFO") != std::string::npos) l->mentions_fifo.store(true);
}

template <typename Pred>
bool wait_for(Pred p) {  // liveness wait, generous; never a timing assertion
  for (int i = 0; i < 20000; ++i) {
    if (p()) return true;
    std::this_thread::sleep_for(std::chrono::microseconds(500));
  }
  return p();
}

}  // namespace

TEST_CASE("loop: starts and stops cleanly many times", "[haptics][thread]") {
  CountingDevice dev;
  HapticLoop loop;
  Logged log;
  LoopOptions o;
  o.log = quiet_log;
  o.log_user = &log;
  for (int i = 0; i < 100; ++i) {
    const std::uint64_t writes_before = dev.writes.load();
    REQUIRE(loop.start(dev, HapticSettings{}, o).ok());
    CHECK(!loop.start(dev, HapticSettings{}, o).ok());  // already running
    if (i % 10 == 0) REQUIRE(wait_for([&] { return dev.reads.load() > writes_before + 3; }));
    loop.stop();
    REQUIRE(!loop.running());
    const LoopReport& r = loop.report();
    CHECK(r.end_reason == LoopEnd::kStopped);
    // Every tick wrote once, plus the final zero command.
    CHECK(dev.writes.load() - writes_before == r.ticks + 1);
    CHECK(dev.last_force_z.load() == 0.0);
    if (!r.realtime) CHECK(log.mentions_fifo.load());  // "log when not permitted"
  }
  CHECK(dev.bad.load() == 0u);
  loop.stop();  // idempotent
}

TEST_CASE("loop: physics models reach the device and readings reach physics", "[haptics][thread]") {
  CountingDevice dev;
  HapticLoop loop;
  Logged log;
  LoopOptions o;
  o.log = quiet_log;
  o.log_user = &log;
  HapticSettings s;
  s.stall_timeout = 10.0;  // this test's physics thread may be descheduled on a busy machine
  REQUIRE(loop.start(dev, s, o).ok());
  std::atomic<bool> done{false};
  std::thread physics([&] {
    std::uint64_t seq = 0;
    while (!done.load()) {
      const DeviceInput in = loop.latest_input();
      LocalForceModel m;
      m.sequence = ++seq;
      m.t0 = loop.now();
      m.x0 = in.position;
      m.f0 = {0.0, 0.0, 1.5};
      loop.publish(m);
      std::this_thread::sleep_for(std::chrono::milliseconds(4));
    }
  });
  REQUIRE(wait_for([&] { return std::abs(dev.last_force_z.load() - 1.5) < 1e-9; }));  // ramp, then held
  REQUIRE(wait_for([&] { return loop.latest_input().position.x > 0.0; }));
  done.store(true);
  physics.join();
  loop.stop();
  CHECK(loop.report().counters.models_seen > 0u);
  CHECK(dev.last_force_z.load() == 0.0);  // let go at the end
  CHECK(dev.bad.load() == 0u);
}

TEST_CASE("loop: the observer sees every tick with its period", "[haptics][thread]") {
  struct Obs {
    std::atomic<std::uint64_t> n{0};
    std::atomic<bool> order_ok{true};
  } obs;
  CountingDevice dev;
  HapticLoop loop;
  LoopOptions o;
  o.log = [](void*, const char*) {};
  o.observer = [](void* u, const TickRecord& r) {
    auto* ob = static_cast<Obs*>(u);
    if (r.index != ob->n.load() || r.result == nullptr || (r.index > 0 && !(r.period > 0.0)))
      ob->order_ok.store(false);
    ob->n.fetch_add(1);
  };
  o.observer_user = &obs;
  REQUIRE(loop.start(dev, HapticSettings{}, o).ok());
  REQUIRE(wait_for([&] { return obs.n.load() >= 20; }));
  loop.stop();
  CHECK(obs.order_ok.load());
  CHECK(obs.n.load() == loop.report().ticks);
}

TEST_CASE("seqlock: readers never see a torn value", "[haptics][thread]") {
  // Every field of the payload equals the sequence number; a torn copy would mix two writes.
  struct Payload {
    std::uint64_t a[24];
  };
  Seqlock<Payload> lock;
  std::atomic<bool> done{false};
  std::atomic<std::uint64_t> torn{0}, reads{0};
  std::thread reader([&] {
    Payload p;
    while (!done.load(std::memory_order_relaxed)) {
      if (!lock.try_read(&p)) continue;
      reads.fetch_add(1, std::memory_order_relaxed);
      for (std::uint64_t v : p.a) {
        if (v != p.a[0]) {
          torn.fetch_add(1);
          break;
        }
      }
    }
  });
  for (std::uint64_t i = 1; i <= 200000; ++i) {
    Payload p;
    for (auto& v : p.a) v = i;
    lock.write(p);
  }
  wait_for([&] { return reads.load() > 1000; });
  done.store(true);
  reader.join();
  CHECK(torn.load() == 0u);
  CHECK(lock.version() == 200000u);
  Payload last;
  REQUIRE(lock.try_read(&last));
  CHECK(last.a[23] == 200000u);
}

namespace {
// Answers every read, with a finite pose for the first 20 reads and inf after that.
class InfAfterDevice final : public Device {
 public:
  const char* name() const override { return "inf-after"; }
  DeviceLimits limits() const override { return {}; }
  DeviceStatus read(double now, DeviceInput* out) override {
    *out = DeviceInput{};
    out->time = now;
    if (++reads_ > 20) out->position.x = std::numeric_limits<double>::infinity();
    return DeviceStatus::kOk;
  }
  DeviceStatus write(const DeviceOutput&) override { return DeviceStatus::kOk; }

 private:
  int reads_ = 0;
};
}  // namespace

TEST_CASE("loop thread: a device that answers only with inf ends the loop as invalid, not lost",
          "[haptics][thread]") {
  InfAfterDevice dev;
  HapticLoop loop;
  HapticSettings s;
  s.device_timeout = 0.02;  // s
  LoopOptions o;
  o.log = [](void*, const char*) {};
  REQUIRE(loop.start(dev, s, o).ok());
  // Liveness wait (not a timing assertion): the loop must end by itself.
  for (int i = 0; i < 10000 && loop.running(); ++i) std::this_thread::sleep_for(std::chrono::milliseconds(1));
  REQUIRE(!loop.running());
  loop.stop();
  CHECK(loop.report().end_reason == LoopEnd::kDeviceInvalid);
  CHECK(loop.report().counters.bad_input > 0);
  CHECK(loop.report().message.find("non-finite") != std::string::npos);
  CHECK(loop.report().message.find("stopped answering") == std::string::npos);
}
