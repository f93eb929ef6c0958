#pragma once

// Counts every heap allocation of the process, for tests that a hot path
// allocates nothing. malloc itself is interposed (glibc supports replacing
// it), or, under AddressSanitizer or ThreadSanitizer, which own malloc, the
// sanitizer's allocation hook counts instead. This catches Eigen's temporaries
// (std::malloc) as well as operator new.
//
// It defines malloc and a test that the counter is not blind: include it
// from exactly one source file of a test executable of its own.

#include <atomic>
#include <cstddef>

#include <gtest/gtest.h>
#include <Eigen/Core>

namespace hps::testing {
namespace allocation_detail {
inline std::atomic<long> allocations{0};
inline std::atomic<bool> counting{false};
inline void count() {
  if (counting.load(std::memory_order_relaxed)) allocations.fetch_add(1);
}
}  // namespace allocation_detail
}  // namespace hps::testing

#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__)
// From the sanitizer runtime (sanitizer/allocator_interface.h, which GCC's
// packages do not install).
extern "C" int __sanitizer_install_malloc_and_free_hooks(void (*malloc_hook)(const volatile void*, std::size_t),
                                                         void (*free_hook)(const volatile void*));
namespace hps::testing::allocation_detail {
inline void on_malloc(const volatile void*, std::size_t) { count(); }
inline void on_free(const volatile void*) {}
inline const int hooks_installed = __sanitizer_install_malloc_and_free_hooks(on_malloc, on_free);
}  // namespace hps::testing::allocation_detail
#else
extern "C" {
void* __libc_malloc(std::size_t);
void* __libc_calloc(std::size_t, std::size_t);
void* __libc_realloc(void*, std::size_t);
void __libc_free(void*);
void* malloc(std::size_t size) {
  hps::testing::allocation_detail::count();
  return __libc_malloc(size);
}
void* calloc(std::size_t count, std::size_t size) {
  hps::testing::allocation_detail::count();
  return __libc_calloc(count, size);
}
void* realloc(void* pointer, std::size_t size) {
  hps::testing::allocation_detail::count();
  return __libc_realloc(pointer, size);
}
void free(void* pointer) { __libc_free(pointer); }
}
#endif

namespace hps::testing {

// Counts the allocations made while it lives.
class CountAllocations {
 public:
  CountAllocations() {
    allocation_detail::allocations = 0;
    allocation_detail::counting = true;
  }
  ~CountAllocations() { allocation_detail::counting = false; }
  CountAllocations(const CountAllocations&) = delete;
  CountAllocations& operator=(const CountAllocations&) = delete;
  long count() const { return allocation_detail::allocations.load(); }
};

// False only when the sanitizer refused the hook (the counter would be blind).
inline bool allocation_counter_installed() {
#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__)
  return allocation_detail::hooks_installed != 0;
#else
  return true;
#endif
}

}  // namespace hps::testing

namespace hps::testing {
namespace {

// Guards the allocation tests of this executable: if the counter were blind,
// they would pass vacuously.
TEST(AllocationCounter, SeesEigenAndNew) {
  ASSERT_TRUE(allocation_counter_installed());
  CountAllocations counter;
  Eigen::VectorXd v(100);
  auto* p = new int[10];
  delete[] p;
  v.resize(1000);
  EXPECT_GE(counter.count(), 2);
}

}  // namespace
}  // namespace hps::testing
