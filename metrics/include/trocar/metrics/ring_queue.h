// RingQueue<T>: a bounded, lock-free multi-producer / single-consumer queue of trivially copyable
// records, used to move samples and events from real-time threads to the recorder's writer thread.
//
// Why this design: the haptic thread (1 kHz) and the physics thread must never block or allocate,
// so a push is a few atomic operations on a ring allocated once at construction. Each slot carries
// a sequence number (the bounded-queue scheme described by D. Vyukov): a producer claims a slot with
// a CAS on the tail counter and publishes it by storing seq = pos + 1; the consumer reads a slot only
// once its sequence says it is published, then frees it by storing seq = pos + capacity.
//
// Thread rules: try_push from any number of threads; try_pop from exactly one thread at a time.
// When full, try_push fails (returns false) instead of waiting: the caller counts the drop.
#pragma once

#include <atomic>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <new>
#include <type_traits>

namespace trocar::metrics {

template <typename T>
class RingQueue {
  static_assert(std::is_trivially_copyable_v<T>, "RingQueue holds plain records only");

 public:
  /// `capacity` is rounded up to a power of two (at least 2). Allocates once, here.
  explicit RingQueue(std::size_t capacity) {
    std::size_t c = 2;
    while (c < capacity) c <<= 1;
    mask_ = c - 1;
    slots_ = std::make_unique<Slot[]>(c);
    for (std::size_t i = 0; i < c; ++i) slots_[i].seq.store(i, std::memory_order_relaxed);
  }
  RingQueue(const RingQueue&) = delete;
  RingQueue& operator=(const RingQueue&) = delete;

  std::size_t capacity() const { return mask_ + 1; }

  /// Copies `value` into the queue. Lock-free, wait-free when uncontended, never allocates.
  /// Returns false when the queue is full.
  bool try_push(const T& value) {
    std::size_t pos = tail_.load(std::memory_order_relaxed);
    for (;;) {
      Slot& slot = slots_[pos & mask_];
      const std::size_t seq = slot.seq.load(std::memory_order_acquire);
      const auto diff = static_cast<std::intptr_t>(seq) - static_cast<std::intptr_t>(pos);
      if (diff == 0) {
        // the slot is free for this position: claim it
        if (tail_.compare_exchange_weak(pos, pos + 1, std::memory_order_relaxed)) {
          slot.value = value;
          slot.seq.store(pos + 1, std::memory_order_release);
          return true;
        }
      } else if (diff < 0) {
        return false;  // the consumer has not freed this slot yet: full
      } else {
        pos = tail_.load(std::memory_order_relaxed);  // another producer got it; retry
      }
    }
  }

  /// Moves the oldest record into `out`. Single consumer only. Returns false when empty.
  bool try_pop(T& out) {
    Slot& slot = slots_[head_ & mask_];
    const std::size_t seq = slot.seq.load(std::memory_order_acquire);
    if (static_cast<std::intptr_t>(seq) - static_cast<std::intptr_t>(head_ + 1) < 0) return false;
    out = slot.value;
    slot.seq.store(head_ + mask_ + 1, std::memory_order_release);
    ++head_;
    return true;
  }

 private:
  struct Slot {
    std::atomic<std::size_t> seq{0};
    T value{};
  };
  // producers and the consumer touch different counters: keep them on separate cache lines
  alignas(64) std::atomic<std::size_t> tail_{0};
  alignas(64) std::size_t head_ = 0;  // consumer only
  std::size_t mask_ = 0;
  std::unique_ptr<Slot[]> slots_;
};

}  // namespace trocar::metrics
