// Counts heap allocations made by this thread's code while a ScopedAllocationCounter is alive.
//
// allocation_counter.cc replaces the global operator new/delete (every form) and, because
// Eigen and MuJoCo allocate with malloc rather than new, interposes malloc, calloc, realloc and
// the aligned variants in the test binary (forwarding to glibc's __libc_* functions). After
// Drake's limit_malloc.h.
//
// Under AddressSanitizer and ThreadSanitizer the interposition is compiled out: those runtimes
// replace malloc and operator new themselves, and memory they hand out must not reach glibc's
// free ("free(): invalid size"). A test that counts starts with
// CONCHRC_SKIP_WITHOUT_ALLOCATION_COUNTER(); (it skips, naming the reason, in such a build).
#ifndef CONCHRC_TESTS_CONTROL_ALLOCATION_COUNTER_H_
#define CONCHRC_TESTS_CONTROL_ALLOCATION_COUNTER_H_

#include <gtest/gtest.h>

// g++ defines __SANITIZE_ADDRESS__ / __SANITIZE_THREAD__; clang answers __has_feature.
#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__)
#define CONCHRC_ALLOCATION_COUNTER_OFF 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer) || __has_feature(thread_sanitizer) || \
    __has_feature(memory_sanitizer)
#define CONCHRC_ALLOCATION_COUNTER_OFF 1
#endif
#endif
#ifndef CONCHRC_ALLOCATION_COUNTER_OFF
#define CONCHRC_ALLOCATION_COUNTER_OFF 0
#endif

// Skips the calling test when this build cannot count allocations (a sanitizer owns malloc).
#define CONCHRC_SKIP_WITHOUT_ALLOCATION_COUNTER()                                         \
  do {                                                                                    \
    if (!::conchrc::control::testing::kCountsAllocations) {                               \
      GTEST_SKIP() << "allocation counting is compiled out: a sanitizer replaces malloc " \
                      "and operator new in this build";                                   \
    }                                                                                     \
  } while (false)

namespace conchrc::control::testing {

// Whether ScopedAllocationCounter works in this build (false under ASan, TSan, MSan).
inline constexpr bool kCountsAllocations = CONCHRC_ALLOCATION_COUNTER_OFF == 0;

// Precondition: kCountsAllocations (constructing one otherwise aborts with a message).

class ScopedAllocationCounter {
 public:
  ScopedAllocationCounter();
  ~ScopedAllocationCounter();
  ScopedAllocationCounter(const ScopedAllocationCounter&) = delete;
  ScopedAllocationCounter& operator=(const ScopedAllocationCounter&) = delete;

  // Allocations (new, new[], malloc, calloc, realloc, aligned) since construction.
  long count() const;
};

}  // namespace conchrc::control::testing

#endif  // CONCHRC_TESTS_CONTROL_ALLOCATION_COUNTER_H_
