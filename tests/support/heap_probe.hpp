// heap_probe.hpp - the heap-allocation detectors of the no-malloc tests.
//
// Two detectors, armed together by heapCallsDuring():
// - Eigen's EIGEN_RUNTIME_NO_MALLOC check (Eigen::internal::
//   set_is_malloc_allowed), whose eigen_assert is redefined here to throw, so
//   that it also fires in a Release build (the target needs -UNDEBUG and
//   EIGEN_RUNTIME_NO_MALLOC) and a test can show that it fires;
// - a replaced global operator new that counts its calls while armed (std
//   containers and strings). It is left out under AddressSanitizer, whose
//   new/delete pairing check would report the replacement's free() of blocks
//   allocated elsewhere; Eigen's check still runs there.
//
// Include it before anything that includes Eigen, in exactly one translation
// unit of a test binary (it defines the replacement operators).
#pragma once

#include <cstdlib>
#include <new>
#include <stdexcept>

#ifdef EIGEN_WORLD_VERSION
#error "heap_probe.hpp must be included before Eigen (it redefines eigen_assert)"
#endif
#define eigen_assert(x)                                             \
  do {                                                              \
    if (!(x)) throw std::runtime_error("eigen_assert failed: " #x); \
  } while (false)
#include <Eigen/Core>

#ifndef EIGEN_RUNTIME_NO_MALLOC
#error "a no-malloc test must be compiled with EIGEN_RUNTIME_NO_MALLOC"
#endif

#if defined(__SANITIZE_ADDRESS__)
#define AEGSBFN_TEST_COUNT_NEW 0
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define AEGSBFN_TEST_COUNT_NEW 0
#endif
#endif
#ifndef AEGSBFN_TEST_COUNT_NEW
#define AEGSBFN_TEST_COUNT_NEW 1  ///< 1: operator new calls are counted
#endif

namespace aegsbfn::test::heap_probe {
inline bool counting = false;
inline long calls = 0;
}  // namespace aegsbfn::test::heap_probe

#if AEGSBFN_TEST_COUNT_NEW
// g++ cannot see that the replaced operator new returns malloc memory.
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic ignored "-Wmismatched-new-delete"
#endif
void* operator new(std::size_t n) {
  if (aegsbfn::test::heap_probe::counting) ++aegsbfn::test::heap_probe::calls;
  if (void* p = std::malloc(n == 0 ? 1 : n)) return p;
  throw std::bad_alloc();
}
void operator delete(void* p) noexcept {
  std::free(p);
}
void operator delete(void* p, std::size_t) noexcept {
  std::free(p);
}
#endif

namespace aegsbfn::test {

/// Runs f with both detectors armed and returns the number of operator new
/// calls it made (always 0 where they are not counted). An Eigen allocation
/// inside f throws std::runtime_error out of here, the detectors disarmed.
template <class F>
long heapCallsDuring(F&& f) {
  struct Armed {
    Armed() {
      heap_probe::calls = 0;
      heap_probe::counting = true;
      Eigen::internal::set_is_malloc_allowed(false);
    }
    ~Armed() {
      Eigen::internal::set_is_malloc_allowed(true);
      heap_probe::counting = false;
    }
    Armed(const Armed&) = delete;
    Armed& operator=(const Armed&) = delete;
  };
  {
    Armed armed;
    f();
  }
  return heap_probe::calls;
}

}  // namespace aegsbfn::test
