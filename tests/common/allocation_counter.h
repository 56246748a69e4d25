// Heap-allocation counting for a test binary: include in exactly one file of the test.
//
// operator new is replaced to count C++ allocations; Eigen allocates with std::malloc, so malloc
// is counted too: through the sanitizer allocator hooks under ASan and TSan, and otherwise by
// interposing malloc/calloc/realloc over glibc's (forwarding to its __libc_* entry points).
// Count with CountAllocations(...) or by setting g_counting.
#pragma once

#include <atomic>
#include <cstddef>
#include <cstdlib>
#include <new>

namespace {
std::atomic<bool> g_counting{false};
std::atomic<long> g_allocations{0};
void CountAllocation() {
  if (g_counting.load(std::memory_order_relaxed)) {
    g_allocations.fetch_add(1, std::memory_order_relaxed);
  }
}
}  // namespace

// the replaced operator new takes its memory from malloc, so free is the matching release
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmismatched-new-delete"
void* operator new(std::size_t size) {
  CountAllocation();
  if (void* p = std::malloc(size == 0 ? 1 : size)) return p;
  throw std::bad_alloc();
}
void* operator new[](std::size_t size) { return operator new(size); }
void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }
// the nothrow forms too (std::stable_sort's buffer), so every new pairs with this delete
void* operator new(std::size_t size, const std::nothrow_t&) noexcept {
  CountAllocation();
  return std::malloc(size == 0 ? 1 : size);
}
void* operator new[](std::size_t size, const std::nothrow_t& tag) noexcept { return operator new(size, tag); }
void operator delete(void* p, const std::nothrow_t&) noexcept { std::free(p); }
void operator delete[](void* p, const std::nothrow_t&) noexcept { std::free(p); }
#pragma GCC diagnostic pop

#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__)
// the sanitizers own malloc, so count through their hooks (declared here: gcc 12 ships no
// sanitizer/allocator_interface.h)
extern "C" {
using SanitizerMallocHook = void (*)(const volatile void*, std::size_t);
using SanitizerFreeHook = void (*)(const volatile void*);
int __sanitizer_install_malloc_and_free_hooks(SanitizerMallocHook, SanitizerFreeHook);
}
namespace {
void MallocHook(const volatile void*, std::size_t) { CountAllocation(); }
void FreeHook(const volatile void*) {}
const int g_hooks_installed = __sanitizer_install_malloc_and_free_hooks(MallocHook, FreeHook);
}  // namespace
#else
extern "C" {
void* __libc_malloc(std::size_t size);
void* __libc_calloc(std::size_t count, std::size_t size);
void* __libc_realloc(void* p, std::size_t size);
void* malloc(std::size_t size) noexcept {
  CountAllocation();
  return __libc_malloc(size);
}
void* calloc(std::size_t count, std::size_t size) noexcept {
  CountAllocation();
  return __libc_calloc(count, size);
}
void* realloc(void* p, std::size_t size) noexcept {
  CountAllocation();
  return __libc_realloc(p, size);
}
}  // extern "C"
#endif

// The number of heap allocations made while f() runs (on any thread).
template <typename F>
long CountAllocations(F&& f) {
  g_allocations.store(0);
  g_counting.store(true);
  f();
  g_counting.store(false);
  return g_allocations.load();
}
