#include "common/Memory.h"

#include <sys/resource.h>

namespace galm {

size_t peakResidentBytes() {
  rusage usage{};
  if (getrusage(RUSAGE_SELF, &usage) != 0) return 0;
  return size_t(usage.ru_maxrss) * 1024;  // kilobytes on Linux
}

}  // namespace galm
