#include "common/Parallel.h"

#include <tbb/blocked_range.h>
#include <tbb/global_control.h>
#include <tbb/parallel_for.h>
#include <tbb/parallel_invoke.h>

#include <algorithm>
#include <memory>
#include <mutex>

namespace galm {

namespace {

std::mutex controlMutex;
std::unique_ptr<tbb::global_control> control;  // the process's thread limit, if set

}  // namespace

void setThreadCount(int threads) {
  std::lock_guard lock(controlMutex);
  control.reset();
  if (threads > 0)
    control = std::make_unique<tbb::global_control>(tbb::global_control::max_allowed_parallelism,
                                                    size_t(threads));
}

int threadCount() {
  return int(tbb::global_control::active_value(tbb::global_control::max_allowed_parallelism));
}

void parallelInvoke(const std::function<void()>& a, const std::function<void()>& b) {
  if (threadCount() == 1) {
    a();
    b();
    return;
  }
  tbb::parallel_invoke(a, b);
}

void parallelChunks(size_t n, size_t grain, const std::function<void(size_t, size_t)>& body) {
  if (n == 0) return;
  grain = std::max<size_t>(grain, 1);
  const size_t chunks = (n + grain - 1) / grain;
  if (chunks == 1 || threadCount() == 1) {
    for (size_t c = 0; c < chunks; ++c) body(c * grain, std::min(n, (c + 1) * grain));
    return;
  }
  // One task per chunk (simple_partitioner with grain 1): the bounds stay those above.
  tbb::parallel_for(
      tbb::blocked_range<size_t>(0, chunks, 1),
      [&](const tbb::blocked_range<size_t>& r) {
        for (size_t c = r.begin(); c < r.end(); ++c) body(c * grain, std::min(n, (c + 1) * grain));
      },
      tbb::simple_partitioner());
}

}  // namespace galm
