// glibc's own entry points stay reachable as __libc_*, so the replacements can forward to
// them without dlsym (which itself may allocate).
#include "alloc_counter.hpp"

#include <dlfcn.h>
#include <pthread.h>

#include <atomic>
#include <cerrno>
#include <cstddef>

extern "C" {
void* __libc_malloc(size_t);
void* __libc_calloc(size_t, size_t);
void* __libc_realloc(void*, size_t);
void __libc_free(void*);
void* __libc_memalign(size_t, size_t);
}

namespace {
std::atomic<bool> g_counting{false};
std::atomic<long> g_allocs{0}, g_frees{0}, g_locks{0};
void count(std::atomic<long>& c) {
  if (g_counting.load(std::memory_order_relaxed)) c.fetch_add(1, std::memory_order_relaxed);
}
using LockFn = int (*)(pthread_mutex_t*);
LockFn real_lock() {
  static LockFn fn = reinterpret_cast<LockFn>(dlsym(RTLD_NEXT, "pthread_mutex_lock"));
  return fn;
}
// Resolve the real lock before any counting starts.
const bool g_lock_resolved = real_lock() != nullptr;
}  // namespace

extern "C" {
void* malloc(size_t n) {
  count(g_allocs);
  return __libc_malloc(n);
}
void* calloc(size_t a, size_t b) {
  count(g_allocs);
  return __libc_calloc(a, b);
}
void* realloc(void* p, size_t n) {
  count(g_allocs);
  return __libc_realloc(p, n);
}
void free(void* p) {
  if (p) count(g_frees);
  __libc_free(p);
}
void* memalign(size_t a, size_t n) {
  count(g_allocs);
  return __libc_memalign(a, n);
}
void* aligned_alloc(size_t a, size_t n) {
  count(g_allocs);
  return __libc_memalign(a, n);
}
int posix_memalign(void** out, size_t a, size_t n) {
  count(g_allocs);
  *out = __libc_memalign(a, n);
  return *out ? 0 : ENOMEM;
}
int pthread_mutex_lock(pthread_mutex_t* m) {
  count(g_locks);
  return real_lock()(m);
}
}

namespace vdrum::test {

void start_counting() {
  (void)g_lock_resolved;
  g_allocs = g_frees = g_locks = 0;
  g_counting = true;
}

AllocCounts stop_counting() {
  g_counting = false;
  return {g_allocs.load(), g_frees.load(), g_locks.load()};
}

}  // namespace vdrum::test
