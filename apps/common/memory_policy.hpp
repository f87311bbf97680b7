#pragma once
// How the tools ask glibc's allocator to treat large buffers (a check's requirements, chunks of
// rows, checkpoints; a path's samples of 2 MiB and more are mapped apart, large_buffer.hpp):
// from the heap, and kept there when freed, so that the next trial path's buffers reuse memory
// the process has touched already. On the virtual machines qpath runs on, each first touch of
// a 4 KiB page costs about 9 us; a fit or a solve builds tens of trial paths. (By default glibc
// maps a buffer afresh when it is larger than its threshold, which starts at 128 KiB and rises
// to the largest mapped buffer freed so far, up to 32 MiB on 64-bit systems; it returns mapped
// buffers when they are freed and trims the heap's top.)
//
// Measured (perf stat -r 10, processes, 3 interleaved rounds, with large_buffer.hpp): the gate
// course's solve 175-178 -> 156-162 ms wall (4800 -> 2570 page faults), the race track's fit
// at 8 m/s 45.3-46.8 -> 43.9-45.2 ms; a plain pathc and a 300-flight sweep the same. The
// memory goes back at exit; the peak resident memory is 1-3 % higher.

#if defined(__GLIBC__)
#include <malloc.h>
#endif

namespace qpath::apps {

//! Large allocations (up to 32 MiB, glibc's limit for this on 64-bit systems) from the heap, and
//! the heap never trimmed while the tool runs. Best effort: elsewhere, or where glibc refuses a
//! value, the allocator's defaults stay (only speed depends on it).
inline void keep_freed_memory() {
#if defined(__GLIBC__)
  constexpr int kMmapThresholdBytes = 32 << 20;
  if (mallopt(M_MMAP_THRESHOLD, kMmapThresholdBytes) == 1) mallopt(M_TRIM_THRESHOLD, -1);
#endif
}

}  // namespace qpath::apps
