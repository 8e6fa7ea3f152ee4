// Counts heap allocations made by this thread's code while a ScopedAllocationCounter is alive.
//
// allocation_counter.cc replaces the global operator new/delete (every form) and, because
// Eigen and MuJoCo allocate with malloc rather than new, interposes malloc, calloc, realloc and
// the aligned variants in the test binary (forwarding to glibc's __libc_* functions). After
// Drake's limit_malloc.h.
#ifndef CONCHRC_TESTS_CONTROL_ALLOCATION_COUNTER_H_
#define CONCHRC_TESTS_CONTROL_ALLOCATION_COUNTER_H_

namespace conchrc::control::testing {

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
