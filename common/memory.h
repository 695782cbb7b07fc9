// Process-wide allocator settings for the programs that move multi-megabyte messages.
#pragma once

#include <malloc.h>

#include <cstdlib>
#include <cstring>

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
inline constexpr int kKeptFreeHeapBytes = 1 << 30;

/* The heap growth step the process runs with: kMallocTunables' top_pad when its
   GLIBC_TUNABLES has one, else glibc's default of 128 KiB. */
inline int TopPadBytes() {
  const char* tunables = std::getenv("GLIBC_TUNABLES");
  const char* key = tunables ? std::strstr(tunables, "glibc.malloc.top_pad=") : nullptr;
  return key ? std::atoi(key + std::strlen("glibc.malloc.top_pad=")) : 128 * 1024;
}
inline void ReuseLargeAllocations() {
  mallopt(M_MMAP_THRESHOLD, 256 << 20);           // blocks below 256 MiB come from the heap
  mallopt(M_TRIM_THRESHOLD, kKeptFreeHeapBytes);  // and freed heap memory is kept up to 1 GiB
}

/* One allocator arena per core (glibc's default is eight per core, at most): a server's
   worker and helper threads each took one of 16 arenas, each arena kept the high-water
   mark of the decisions and integrations that ran on it, and after ten rounds of 16
   planner sessions created and deleted the planner held 110-280 MB with 20 MB in use;
   with one per core it held 49-52 MB after every round, and its peak under the load fell
   from about 500 to 300 MB, at the same latency. Call at the start of a server's main(). */
inline void OneArenaPerCore(unsigned cores) { mallopt(M_ARENA_MAX, static_cast<int>(cores < 1 ? 1 : cores)); }

/* Drops `owner` and gives the memory it held back to the system, not just to the
   allocator. Call when a large owner goes away for good (a deleted planner session), not
   on a hot path: it walks the heap (a few milliseconds). While it frees, the allocator
   trims what it frees: the free top of a thread's arena is returned only as it is freed
   (malloc_trim returns the free pages inside the arenas and the main heap's top, not the
   other arenas' tops), and with the 1 GiB threshold above and kMallocTunables' 64 MiB
   top pad per arena they were kept — after ten rounds of 16 planner sessions created and
   deleted, 150-280 MB stayed resident with 1 MB in use. If `owner` was not the last
   reference, what the others free later is kept as usual. */
template <typename T>
void FreeAndReleaseMemory(T* owner) {
  mallopt(M_TRIM_THRESHOLD, 128 * 1024);
  mallopt(M_TOP_PAD, 0);
  owner->reset();
  malloc_trim(0);
  mallopt(M_TOP_PAD, TopPadBytes());
  mallopt(M_TRIM_THRESHOLD, kKeptFreeHeapBytes);
}

}  // namespace save
