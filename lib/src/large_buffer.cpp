#include "qpath/large_buffer.hpp"

#include <cstdint>

#include <sys/mman.h>

namespace qpath {

namespace {

constexpr std::size_t kHugePage = std::size_t{2} << 20;

std::size_t mapped_size(std::size_t bytes) {
  return (bytes + kHugePage - 1) / kHugePage * kHugePage;
}

}  // namespace

void* allocate_large_buffer(std::size_t bytes, std::size_t align) {
  if (bytes < kHugePage) return ::operator new(bytes, std::align_val_t(align));
  const std::size_t size = mapped_size(bytes);
  if (size < bytes || size + kHugePage < size) throw std::bad_alloc();
  // Mapped with a huge page to spare, then trimmed to the aligned part.
  void* const mapped =
      ::mmap(nullptr, size + kHugePage, PROT_READ | PROT_WRITE, MAP_PRIVATE | MAP_ANONYMOUS, -1, 0);
  if (mapped == MAP_FAILED) throw std::bad_alloc();
  const auto start = reinterpret_cast<std::uintptr_t>(mapped);
  const std::uintptr_t aligned = (start + kHugePage - 1) & ~(kHugePage - 1);
  if (aligned > start) ::munmap(mapped, aligned - start);
  const std::uintptr_t end = start + size + kHugePage;
  if (end > aligned + size) ::munmap(reinterpret_cast<void*>(aligned + size), end - aligned - size);
  void* const p = reinterpret_cast<void*>(aligned);
#ifdef MADV_HUGEPAGE  // (Linux)
  ::madvise(p, size, MADV_HUGEPAGE);
#endif
  return p;
}

void prefault_large_buffer(void* p, std::size_t bytes) noexcept {
  if (bytes < kHugePage) return;
#ifdef MADV_POPULATE_WRITE
  // Linux >= 5.14; elsewhere the call fails and the pages are faulted in as they are touched.
  ::madvise(p, bytes, MADV_POPULATE_WRITE);
#else
  (void)p;
#endif
}

void release_large_buffer(void* p, std::size_t bytes, std::size_t align) noexcept {
  if (!p) return;
  if (bytes < kHugePage) {
    ::operator delete(p, std::align_val_t(align));
    return;
  }
  ::munmap(p, mapped_size(bytes));
}

}  // namespace qpath
