// RingQueue: FIFO order, full/empty behaviour, and no loss or reordering with several producers.
#include <catch2/catch.hpp>

#include <thread>
#include <vector>

#include "trocar/metrics/ring_queue.h"

using trocar::metrics::RingQueue;

TEST_CASE("ring queue is FIFO and reports full and empty", "[ring]") {
  RingQueue<int> q(5);
  CHECK(q.capacity() == 8);  // rounded up to a power of two
  int out = 0;
  CHECK_FALSE(q.try_pop(out));
  for (int i = 0; i < 8; ++i) CHECK(q.try_push(i));
  CHECK_FALSE(q.try_push(99));  // full: refuses, does not overwrite
  for (int i = 0; i < 8; ++i) {
    REQUIRE(q.try_pop(out));
    CHECK(out == i);
  }
  CHECK_FALSE(q.try_pop(out));
  // wrap around many times
  for (int i = 0; i < 1000; ++i) {
    REQUIRE(q.try_push(i));
    REQUIRE(q.try_pop(out));
    CHECK(out == i);
  }
}

TEST_CASE("ring queue with three producers delivers every record once, in each producer's order", "[ring]") {
  struct Rec {
    int producer;
    int seq;
  };
  RingQueue<Rec> q(1024);
  constexpr int kPerProducer = 50000;
  std::vector<std::thread> producers;
  for (int p = 0; p < 3; ++p)
    producers.emplace_back([&q, p] {
      for (int i = 0; i < kPerProducer; ++i)
        while (!q.try_push(Rec{p, i})) std::this_thread::yield();  // full: the consumer catches up
    });
  int next[3] = {0, 0, 0};
  int received = 0;
  bool in_order = true;
  while (received < 3 * kPerProducer) {
    Rec r;
    if (!q.try_pop(r)) {
      std::this_thread::yield();
      continue;
    }
    if (r.seq != next[r.producer]) in_order = false;
    next[r.producer] = r.seq + 1;
    ++received;
  }
  for (auto& t : producers) t.join();
  CHECK(in_order);
  CHECK(next[0] == kPerProducer);
  CHECK(next[1] == kPerProducer);
  CHECK(next[2] == kPerProducer);
  Rec extra;
  CHECK_FALSE(q.try_pop(extra));
}
