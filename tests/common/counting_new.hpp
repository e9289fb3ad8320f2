// Counts heap allocations by replacing the global operator new (and its
// nothrow and array forms; the deletes to match). Include it in exactly one
// .cpp of a test program; read `dualpeg_test::allocations` before and after
// the code under test.
#pragma once

#include <atomic>
#include <cstdlib>
#include <new>

namespace dualpeg_test {
inline std::atomic<long> allocations{0};
}

void* operator new(std::size_t n) {
  ++dualpeg_test::allocations;
  if (void* p = std::malloc(n ? n : 1)) return p;
  throw std::bad_alloc();
}
void* operator new[](std::size_t n) { return operator new(n); }
void* operator new(std::size_t n, const std::nothrow_t&) noexcept {
  ++dualpeg_test::allocations;
  return std::malloc(n ? n : 1);
}
void* operator new[](std::size_t n, const std::nothrow_t& t) noexcept { return operator new(n, t); }
void operator delete(void* p) noexcept { std::free(p); }
void operator delete(void* p, const std::nothrow_t&) noexcept { std::free(p); }
void operator delete[](void* p, const std::nothrow_t&) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }
