#pragma once
// Memory for large arrays (a path's samples): buffers of 2 MiB and more are mapped on their
// own, aligned to and rounded up to 2 MiB, and the kernel is asked to back them with huge
// pages. On the virtual machines qpath runs on, a first touch of a 4 KiB page
// costs about 9 us (a 4 MiB buffer: 7.8 ms in 4 KiB faults, 0.13 ms in huge pages); a buffer
// from malloc is aligned to nothing, so the huge pages that fit inside it miss up to 2 MiB at
// each end, and a path of a few MiB got none. Smaller buffers come from operator new. The pages
// are mapped as they are first written (a vector's spare capacity costs nothing), or at once
// where the caller knows it will write them all (prefault_large_buffer).

#include <cstddef>
#include <limits>
#include <new>

namespace qpath {

//! bytes of memory aligned to at least align (a power of two, at most 4 KiB); throws
//! std::bad_alloc. Release with release_large_buffer(p, bytes, align).
void* allocate_large_buffer(std::size_t bytes, std::size_t align);
//! Maps the pages of a buffer of allocate_large_buffer(bytes, ...) that will all be written, at
//! once (one call instead of a fault per huge page); nothing for a buffer below 2 MiB.
void prefault_large_buffer(void* p, std::size_t bytes) noexcept;
//! Releases a buffer of allocate_large_buffer(bytes, align).
void release_large_buffer(void* p, std::size_t bytes, std::size_t align) noexcept;

//! A standard allocator over allocate_large_buffer, for std::vector (stateless: all equal).
template <class T>
struct LargeBufferAllocator {
  using value_type = T;
  LargeBufferAllocator() = default;
  template <class U>
  LargeBufferAllocator(const LargeBufferAllocator<U>&) noexcept {}
  T* allocate(std::size_t n) {
    if (n > std::numeric_limits<std::size_t>::max() / sizeof(T)) throw std::bad_array_new_length();
    return static_cast<T*>(allocate_large_buffer(n * sizeof(T), alignof(T)));
  }
  void deallocate(T* p, std::size_t n) noexcept {
    release_large_buffer(p, n * sizeof(T), alignof(T));
  }
  template <class U>
  bool operator==(const LargeBufferAllocator<U>&) const noexcept {
    return true;
  }
};

}  // namespace qpath
