// Counts calls to the global operator new, to show that code allocates
// nothing on the heap. The header replaces the global operator new and
// delete, so exactly one file of a test binary may include it.
#ifndef LIESLAM_TESTS_TESTING_ALLOCATION_COUNTER_H_
#define LIESLAM_TESTS_TESTING_ALLOCATION_COUNTER_H_

#include <atomic>
#include <cstdlib>
#include <new>

namespace lieslam::testing {
namespace internal {
inline std::atomic<long> g_allocations{0};
}  // namespace internal

inline long AllocationCount() { return internal::g_allocations.load(); }

}  // namespace lieslam::testing

void* operator new(std::size_t size) {
  ++lieslam::testing::internal::g_allocations;
  if (void* p = std::malloc(size == 0 ? 1 : size)) return p;
  throw std::bad_alloc();
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }

#endif  // LIESLAM_TESTS_TESTING_ALLOCATION_COUNTER_H_
