// tests/support/count_allocations.hpp: replaces the global operator new/delete with counting
// versions. Include it in exactly ONE source file of a test binary (the replacement is global
// and affects every test linked into that binary), then measure with allocations_during(f).
#pragma once

#include <atomic>
#include <cstdlib>
#include <new>

namespace dremlib::test {
inline std::atomic<long> g_allocations{0};

/// How many times operator new ran while f() ran.
template <typename F>
long allocations_during(F&& f) {
  const long before = g_allocations.load();
  f();
  return g_allocations.load() - before;
}
}  // namespace dremlib::test

// The replacements pair malloc with free by design; GCC cannot see that across the boundary.
#pragma GCC diagnostic ignored "-Wmismatched-new-delete"

void* operator new(std::size_t n) {
  ++dremlib::test::g_allocations;
  if (void* p = std::malloc(n ? n : 1)) return p;
  throw std::bad_alloc();
}
void* operator new[](std::size_t n) {
  ++dremlib::test::g_allocations;
  if (void* p = std::malloc(n ? n : 1)) return p;
  throw std::bad_alloc();
}
void operator delete(void* p) noexcept {
  std::free(p);
}
void operator delete[](void* p) noexcept {
  std::free(p);
}
void operator delete(void* p, std::size_t) noexcept {
  std::free(p);
}
void operator delete[](void* p, std::size_t) noexcept {
  std::free(p);
}
