// The allocation counter's replacements of the C and C++ allocation functions.
// Counters are thread-local (initial-exec: reading them never allocates), so
// threads other than the armed one, e.g. the recording writer's, do not count.
#include "tests/common/alloc_counter.h"

#include <cerrno>
#include <cstddef>
#include <cstdlib>
#include <new>

#if defined(__SANITIZE_ADDRESS__)
#define TB_ALLOC_ASAN 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define TB_ALLOC_ASAN 1
#endif
#endif
#ifndef TB_ALLOC_ASAN
#define TB_ALLOC_ASAN 0
#endif

#if TB_ALLOC_ASAN
// From <sanitizer/allocator_interface.h>, which Debian's GCC does not ship.
extern "C" int __sanitizer_install_malloc_and_free_hooks(void (*malloc_hook)(const volatile void*, std::size_t),
                                                          void (*free_hook)(const volatile void*));
#endif

namespace {

#define TB_TLS __attribute__((tls_model("initial-exec"))) thread_local
TB_TLS int g_depth = 0;           // live AllocationCounters on this thread
TB_TLS int64_t g_allocations = 0;  // counted while g_depth > 0
TB_TLS int64_t g_new_calls = 0;    // of which through operator new

inline void Count() {
  if (g_depth > 0) ++g_allocations;
}

}  // namespace

#if TB_ALLOC_ASAN

// ASan intercepts every allocation function itself (replacing them here would
// bypass its checks); its hook sees malloc and operator new alike.
namespace {
void OnMalloc(const volatile void*, std::size_t) { Count(); }
void OnFree(const volatile void*) {}
bool InstallHooks() { return __sanitizer_install_malloc_and_free_hooks(OnMalloc, OnFree) != 0; }
}  // namespace

#else  // !TB_ALLOC_ASAN

// glibc's own entry points (exported for exactly this use): forwarding to them
// instead of dlsym(RTLD_NEXT) cannot recurse. free() stays glibc's.
extern "C" {
void* __libc_malloc(std::size_t size);
void* __libc_calloc(std::size_t n, std::size_t size);
void* __libc_realloc(void* p, std::size_t size);
void* __libc_memalign(std::size_t alignment, std::size_t size);

void* malloc(std::size_t size) {
  Count();
  return __libc_malloc(size);
}
void* calloc(std::size_t n, std::size_t size) {
  Count();
  return __libc_calloc(n, size);
}
void* realloc(void* p, std::size_t size) {
  Count();
  return __libc_realloc(p, size);
}
void* memalign(std::size_t alignment, std::size_t size) {
  Count();
  return __libc_memalign(alignment, size);
}
void* aligned_alloc(std::size_t alignment, std::size_t size) {
  Count();
  return __libc_memalign(alignment, size);
}
int posix_memalign(void** out, std::size_t alignment, std::size_t size) {
  Count();
  if (alignment % sizeof(void*) != 0 || (alignment & (alignment - 1)) != 0) return EINVAL;
  void* p = __libc_memalign(alignment, size);
  if (p == nullptr) return ENOMEM;
  *out = p;
  return 0;
}
}  // extern "C"

namespace {
void* NewImpl(std::size_t size, std::size_t alignment, bool nothrow) {
  Count();
  if (g_depth > 0) ++g_new_calls;
  if (size == 0) size = 1;
  for (;;) {
    void* p = alignment > alignof(std::max_align_t) ? __libc_memalign(alignment, size)
                                                     : __libc_malloc(size);
    if (p != nullptr) return p;
    std::new_handler handler = std::get_new_handler();
    if (handler == nullptr) {
      if (nothrow) return nullptr;
      throw std::bad_alloc();
    }
    handler();
  }
}
}  // namespace

void* operator new(std::size_t n) { return NewImpl(n, 0, false); }
void* operator new[](std::size_t n) { return NewImpl(n, 0, false); }
void* operator new(std::size_t n, const std::nothrow_t&) noexcept {
  try {
    return NewImpl(n, 0, true);
  } catch (...) {
    return nullptr;
  }
}
void* operator new[](std::size_t n, const std::nothrow_t& t) noexcept { return operator new(n, t); }
void* operator new(std::size_t n, std::align_val_t a) {
  return NewImpl(n, static_cast<std::size_t>(a), false);
}
void* operator new[](std::size_t n, std::align_val_t a) {
  return NewImpl(n, static_cast<std::size_t>(a), false);
}
void* operator new(std::size_t n, std::align_val_t a, const std::nothrow_t&) noexcept {
  try {
    return NewImpl(n, static_cast<std::size_t>(a), true);
  } catch (...) {
    return nullptr;
  }
}
void* operator new[](std::size_t n, std::align_val_t a, const std::nothrow_t& t) noexcept {
  return operator new(n, a, t);
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }
void operator delete(void* p, const std::nothrow_t&) noexcept { std::free(p); }
void operator delete[](void* p, const std::nothrow_t&) noexcept { std::free(p); }
void operator delete(void* p, std::align_val_t) noexcept { std::free(p); }
void operator delete[](void* p, std::align_val_t) noexcept { std::free(p); }
void operator delete(void* p, std::size_t, std::align_val_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t, std::align_val_t) noexcept { std::free(p); }
void operator delete(void* p, std::align_val_t, const std::nothrow_t&) noexcept { std::free(p); }
void operator delete[](void* p, std::align_val_t, const std::nothrow_t&) noexcept { std::free(p); }

#endif  // TB_ALLOC_ASAN

namespace tb::testing_util {

const char* AllocationCountingMode() { return TB_ALLOC_ASAN ? "asan-hook" : "malloc+new"; }

AllocationCounter::AllocationCounter() {
#if TB_ALLOC_ASAN
  static const bool installed = InstallHooks();
  (void)installed;
#endif
  start_ = g_allocations;
  start_new_ = g_new_calls;
  ++g_depth;
}

AllocationCounter::~AllocationCounter() { --g_depth; }

int64_t AllocationCounter::count() const { return g_allocations - start_; }

int64_t AllocationCounter::operatorNewCount() const {
  return TB_ALLOC_ASAN ? -1 : g_new_calls - start_new_;
}

}  // namespace tb::testing_util
