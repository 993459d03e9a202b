#include "common/Memory.h"

#include <sys/mman.h>
#include <sys/resource.h>
#include <unistd.h>

#include <algorithm>
#include <cstdint>

#include "common/Parallel.h"

namespace galm {

size_t peakResidentBytes() {
  rusage usage{};
  if (getrusage(RUSAGE_SELF, &usage) != 0) return 0;
  return size_t(usage.ru_maxrss) * 1024;  // kilobytes on Linux
}

void prefault(void* begin, size_t bytes) {
#ifdef MADV_POPULATE_WRITE
  // Chunks of whole huge pages (2 MB), so that no two threads fault the same one; the
  // chunk bounds decide only who faults which page, not what any page holds.
  constexpr uintptr_t kChunk = uintptr_t(2) << 20;
  const uintptr_t page = uintptr_t(sysconf(_SC_PAGESIZE));
  const uintptr_t first = (reinterpret_cast<uintptr_t>(begin) + page - 1) / page * page;
  const uintptr_t last = (reinterpret_cast<uintptr_t>(begin) + bytes) / page * page;
  if (last <= first || last - first < 2 * kChunk) return;  // not worth a task
  const uintptr_t alignedFirst = (first + kChunk - 1) / kChunk * kChunk;
  const size_t chunks = size_t((last - alignedFirst + kChunk - 1) / kChunk) + 1;
  parallelFor(chunks, 1, [&](size_t c) {
    const uintptr_t from = c == 0 ? first : alignedFirst + (c - 1) * kChunk;
    const uintptr_t to = c == 0 ? alignedFirst : std::min(last, alignedFirst + c * kChunk);
    // Errors (an old kernel's EINVAL) leave the pages to be faulted on first use.
    if (to > from) madvise(reinterpret_cast<void*>(from), size_t(to - from), MADV_POPULATE_WRITE);
  });
#else
  (void)begin;
  (void)bytes;
#endif
}

}  // namespace galm
