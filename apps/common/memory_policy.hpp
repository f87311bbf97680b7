#pragma once
// How the tools ask glibc's allocator to treat large buffers (a path's samples, a chunk of rows,
// a check's requirements): from the heap, and kept there when freed, so that the next path
// reuses memory the process has touched already. On the virtual machines qpath runs on, each
// first touch of fresh memory costs a page fault and the host's allocation behind it; a fit or
// a solve generates tens of trial paths. (By default glibc maps every buffer above 128 KiB to
// 32 MiB afresh and returns it when freed, and trims the heap's top.)
//
// Measured (perf stat -r 10, processes, 3 interleaved rounds): the race track's fit at 8 m/s
// 47-49 -> 41-42.5 ms wall (2194 -> 1625 page faults), the gate course's solve 205-211 ->
// 184-185 ms (9250 -> 5800), a plain pathc the same. The memory goes back at exit; the peak
// resident memory is 1-3 % higher.

#include <malloc.h>

namespace qpath::apps {

//! Large allocations (up to 32 MiB, glibc's limit for this) from the heap, and the heap never
//! trimmed while the tool runs.
inline void keep_freed_memory() {
  constexpr int kMmapThresholdBytes = 32 << 20;
  mallopt(M_MMAP_THRESHOLD, kMmapThresholdBytes);
  mallopt(M_TRIM_THRESHOLD, -1);
}

}  // namespace qpath::apps
