// Counting replacement of the global operator new, for tests that check a loop allocates nothing.
// Include it in exactly ONE translation unit of a test executable (it defines the replaced
// operators); switch counting on only around the measured code:
//   trocar::test::g_allocations = 0; trocar::test::g_counting = true; ...; g_counting = false;
#pragma once

#include <atomic>
#include <cstdlib>
#include <new>

// The replaced operators pair malloc with free; GCC cannot see that through inlining.
#pragma GCC diagnostic ignored "-Wmismatched-new-delete"

namespace trocar::test {
inline std::atomic<bool> g_counting{false};
inline std::atomic<long> g_allocations{0};
}  // namespace trocar::test

void* operator new(std::size_t size) {
  if (trocar::test::g_counting.load(std::memory_order_relaxed)) trocar::test::g_allocations.fetch_add(1);
  if (void* p = std::malloc(size == 0 ? 1 : size)) return p;
  throw std::bad_alloc();
}
void* operator new[](std::size_t size) { return operator new(size); }
void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }
