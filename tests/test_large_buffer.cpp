// The allocator of path samples (large_buffer.hpp): small buffers from operator new, large ones
// mapped on their own and aligned to 2 MiB; every byte usable; vectors of samples behave as
// any vector.
#include <catch2/catch.hpp>

#include <cstdint>
#include <cstring>
#include <random>

#include "qpath/large_buffer.hpp"
#include "qpath/path/path.hpp"

namespace {

constexpr std::size_t kHugePage = std::size_t{2} << 20;

bool aligned_to(const void* p, std::size_t align) {
  return reinterpret_cast<std::uintptr_t>(p) % align == 0;
}

}  // namespace

TEST_CASE("large buffers: aligned, writable to the last byte, released") {
  std::mt19937 rng(20261224);
  std::uniform_int_distribution<std::size_t> small(1, kHugePage - 1),
      large(kHugePage, 5 * kHugePage + 12345);
  for (int i = 0; i < 40; ++i) {
    const bool is_large = i % 2 == 1;
    const std::size_t bytes = is_large ? large(rng) : small(rng);
    for (const std::size_t align : {std::size_t{8}, std::size_t{16}, std::size_t{64}}) {
      INFO(bytes << " bytes, aligned to " << align);
      auto* p = static_cast<unsigned char*>(qpath::allocate_large_buffer(bytes, align));
      REQUIRE(p != nullptr);
      CHECK(aligned_to(p, align));
      if (is_large) CHECK(aligned_to(p, kHugePage));
      // Fresh mappings read as zeros; every byte takes a write.
      if (is_large) CHECK((p[0] == 0 && p[bytes - 1] == 0));
      std::memset(p, 0xA5, bytes);
      CHECK(p[bytes - 1] == 0xA5);
      qpath::release_large_buffer(p, bytes, align);
    }
  }
  qpath::release_large_buffer(nullptr, kHugePage, 16);  // as free(nullptr): nothing
}

TEST_CASE("large buffers: either side of 2 MiB, and prefaulted") {
  for (const std::size_t bytes : {kHugePage - 1, kHugePage, kHugePage + 1, 3 * kHugePage}) {
    INFO(bytes << " bytes");
    auto* p = static_cast<unsigned char*>(qpath::allocate_large_buffer(bytes, 16));
    CHECK(aligned_to(p, bytes < kHugePage ? 16 : kHugePage));
    qpath::prefault_large_buffer(p, bytes);  // mapped at once where large; nothing where small
    std::memset(p, 0x5A, bytes);
    CHECK((p[0] == 0x5A && p[bytes - 1] == 0x5A));
    qpath::release_large_buffer(p, bytes, 16);
  }
}

TEST_CASE("large buffers: a path's samples grow, copy and shrink like any vector") {
  qpath::PathSamples samples;
  for (int i = 0; i < 40'000; ++i) {  // through the 2 MiB threshold (128 B a sample)
    qpath::PathSample s;
    s.l_m = 0.01 * i;
    s.command = i;
    samples.push_back(s);
  }
  REQUIRE(samples.size() == 40'000);
  CHECK(samples.capacity() * sizeof(qpath::PathSample) >= kHugePage);
  CHECK(aligned_to(samples.data(), kHugePage));
  const qpath::PathSamples copy = samples;
  CHECK(aligned_to(copy.data(), kHugePage));
  for (std::size_t i = 0; i < copy.size(); i += 997) {
    CHECK(copy[i].command == static_cast<int>(i));
    CHECK(copy[i].l_m == samples[i].l_m);
  }
  samples.resize(100);
  samples.shrink_to_fit();  // now below the threshold: from operator new
  CHECK(samples.size() == 100);
  CHECK(samples.back().command == 99);
  CHECK(copy.back().command == 39'999);
}
