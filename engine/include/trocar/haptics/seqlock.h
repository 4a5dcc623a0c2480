// Seqlock<T>: a single-writer, lock-free exchange of one small plain struct between two threads.
//
// The writer never waits. A reader copies the payload and retries only if a write overlapped the
// copy; try_read() bounds the retries so the haptic thread can never be held up by physics (on
// failure it keeps the value it had). The payload is stored as relaxed atomic 64-bit words, so a
// torn copy is detected by the sequence check and is never undefined behaviour; the fences give the
// usual seqlock ordering (writer: odd, release fence, data, even with release; reader: acquire
// load, data, acquire fence, re-check).
#pragma once

#include <atomic>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <type_traits>

namespace trocar::haptics {

template <typename T>
class Seqlock {
  static_assert(std::is_trivially_copyable_v<T>, "Seqlock payloads must be plain data");
  static constexpr std::size_t kWords = (sizeof(T) + 7) / 8;

 public:
  Seqlock() {
    const T zero{};
    std::uint64_t buf[kWords] = {};
    std::memcpy(buf, &zero, sizeof(T));
    for (std::size_t i = 0; i < kWords; ++i) words_[i].store(buf[i], std::memory_order_relaxed);
  }
  Seqlock(const Seqlock&) = delete;
  Seqlock& operator=(const Seqlock&) = delete;

  /// Publishes `value`. Only one thread may write.
  void write(const T& value) {
    std::uint64_t buf[kWords] = {};
    std::memcpy(buf, &value, sizeof(T));
    const std::uint64_t s = seq_.load(std::memory_order_relaxed);
    seq_.store(s + 1, std::memory_order_relaxed);
    std::atomic_thread_fence(std::memory_order_release);
    for (std::size_t i = 0; i < kWords; ++i) words_[i].store(buf[i], std::memory_order_relaxed);
    seq_.store(s + 2, std::memory_order_release);
  }

  /// Copies the latest value into *out; false (and *out untouched) if `attempts` copies all
  /// overlapped a write.
  bool try_read(T* out, int attempts = 4) const {
    for (int a = 0; a < attempts; ++a) {
      const std::uint64_t s1 = seq_.load(std::memory_order_acquire);
      if (s1 & 1u) continue;  // a write is in progress
      std::uint64_t buf[kWords];
      for (std::size_t i = 0; i < kWords; ++i) buf[i] = words_[i].load(std::memory_order_relaxed);
      std::atomic_thread_fence(std::memory_order_acquire);
      if (seq_.load(std::memory_order_relaxed) == s1) {
        std::memcpy(out, buf, sizeof(T));
        return true;
      }
    }
    return false;
  }

  /// Reads, retrying until a consistent copy is obtained (for threads that may spin briefly).
  T read() const {
    T value;
    while (!try_read(&value, 1 << 20)) {
    }
    return value;
  }

  /// Number of writes so far.
  std::uint64_t version() const { return seq_.load(std::memory_order_acquire) / 2; }

 private:
  alignas(64) std::atomic<std::uint64_t> seq_{0};
  std::atomic<std::uint64_t> words_[kWords];
};

}  // namespace trocar::haptics
