// Process-wide allocator settings for the programs that move multi-megabyte messages.
#pragma once

#include <malloc.h>

namespace save {

/* The glibc tunables the programs run best with, set in the environment of every process
   `save` starts (unless GLIBC_TUNABLES is set already) and in docs/configuration.md for
   servers started by hand: glibc reads them before main(), so a program cannot set them
   for itself. A page fault costs about 10 us on this virtual machine, and an episode took
   some 65 000 of them as the map and the message buffers grew (about 5 % of its CPU).
   With the heap grown 64 MiB at a time and advised for transparent huge pages, the
   planner took 1 300 instead of 42 000. */
inline constexpr const char* kMallocTunables = "glibc.malloc.hugetlb=1:glibc.malloc.top_pad=67108864";

/* Every capture is a few megabytes (640 x 480 points) allocated and freed several times on
   its way from the camera to the map. glibc serves blocks that large with mmap and gives
   them back with munmap, so each capture page-faults its buffers in again — on this
   virtual machine a quarter of an episode's CPU time went to those faults. Serving them
   from the heap and keeping freed memory for reuse makes episodes about 1.6 times faster
   (apartment_4: 15-16 to 24-25 sim seconds per wall second). The cost: memory freed
   after a peak stays with the process. Call once, at the start of main(). */
inline void ReuseLargeAllocations() {
  mallopt(M_MMAP_THRESHOLD, 256 << 20);   // blocks below 256 MiB come from the heap
  mallopt(M_TRIM_THRESHOLD, 1 << 30);     // and freed heap memory is kept up to 1 GiB
}

/* Gives the memory the allocator holds free back to the system: the kept top of the heap
   (ReuseLargeAllocations keeps up to 1 GiB of it) and the free pages inside it. Call when
   a large owner went away for good (a deleted planner session), not on a hot path: it
   walks the heap (a few milliseconds). */
inline void ReleaseFreeMemory() { malloc_trim(0); }

}  // namespace save
