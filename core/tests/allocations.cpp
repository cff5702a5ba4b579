// The interposed allocators (allocations.hpp): glibc's own, counted.
#include "allocations.hpp"

#include <atomic>
#include <cerrno>
#include <cstddef>

extern "C" {
void *__libc_malloc(std::size_t size);
void *__libc_calloc(std::size_t count, std::size_t size);
void *__libc_realloc(void *pointer, std::size_t size);
void *__libc_memalign(std::size_t alignment, std::size_t size);
}

namespace {
std::atomic<long> counted{0};
}

extern "C" {
void *malloc(std::size_t size) {
  ++counted;
  return __libc_malloc(size);
}
void *calloc(std::size_t count, std::size_t size) {
  ++counted;
  return __libc_calloc(count, size);
}
void *realloc(void *pointer, std::size_t size) {
  ++counted;
  return __libc_realloc(pointer, size);
}
void *memalign(std::size_t alignment, std::size_t size) {
  ++counted;
  return __libc_memalign(alignment, size);
}
void *aligned_alloc(std::size_t alignment, std::size_t size) {
  ++counted;
  return __libc_memalign(alignment, size);
}
int posix_memalign(void **pointer, std::size_t alignment, std::size_t size) {
  ++counted;
  *pointer = __libc_memalign(alignment, size);
  return *pointer == nullptr ? ENOMEM : 0;
}
}

namespace biped_gaits::testing {

long allocations() { return counted.load(); }

}  // namespace biped_gaits::testing
