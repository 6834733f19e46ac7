#pragma once
// How the process's allocator treats large blocks.
//
// Images, flow fields and depth maps (1–3 MB each) are allocated and freed for every frame and
// every pair. glibc gives such blocks back to the kernel when they are freed (as mmap'd chunks,
// or by trimming a thread's heap), and the next allocation faults every page in again: on this
// machine that was half of a pair's optical-flow time (docs/benchmarks.md, "Depth per pair").
// Keeping them in the heap costs a resident peak that no longer shrinks after a burst.

namespace parallax {

/// Call once at the start of main(), before any thread starts. Does nothing off glibc.
void keepLargeAllocationsInHeap();

}  // namespace parallax
