#pragma once
/// \file Parallel.h
/// Threads for independent work, with results that do not depend on the thread count:
/// work is cut into chunks whose bounds depend only on the problem size, each chunk writes
/// only its own slots or its own buffer, and results are joined in chunk order. TBB
/// (already in the process through OCCT) runs the chunks.

#include <algorithm>
#include <cstddef>
#include <functional>
#include <vector>

namespace galm {

/// Sets the number of worker threads for the rest of the process (0: all cores). Replaces
/// any earlier setting.
void setThreadCount(int threads);

/// The number of threads parallel work may use now.
int threadCount();

/// Calls body(begin, end) for consecutive chunks [begin, end) of [0, n), at most `grain`
/// items each, possibly on several threads at once. The chunk bounds depend only on n and
/// grain. body must only touch what belongs to its own items.
void parallelChunks(size_t n, size_t grain, const std::function<void(size_t, size_t)>& body);

/// Calls a() and b(), possibly at once on two threads (one thread: a, then b). They must
/// not touch what the other writes. An exception from one may keep the other from running
/// at all, and is rethrown here: catch it inside where the other must run.
void parallelInvoke(const std::function<void()>& a, const std::function<void()>& b);

/// Calls body(i) for every i in [0, n), possibly on several threads at once.
template <class Body>
void parallelFor(size_t n, size_t grain, const Body& body) {
  parallelChunks(n, grain, [&](size_t begin, size_t end) {
    for (size_t i = begin; i < end; ++i) body(i);
  });
}

/// The indices i in [0, n) with keep(i), in increasing order: chunks of `grain` count and
/// then write their own part of the result, possibly on several threads at once.
template <class Index, class Keep>
std::vector<Index> parallelSelect(size_t n, size_t grain, const Keep& keep) {
  grain = std::max<size_t>(grain, 1);
  std::vector<size_t> start((n + grain - 1) / grain + 1, 0);
  parallelChunks(n, grain, [&](size_t begin, size_t end) {
    size_t count = 0;
    for (size_t i = begin; i < end; ++i) count += keep(i) ? 1 : 0;
    start[begin / grain + 1] = count;
  });
  for (size_t c = 1; c < start.size(); ++c) start[c] += start[c - 1];
  std::vector<Index> out(start.back());
  parallelChunks(n, grain, [&](size_t begin, size_t end) {
    size_t at = start[begin / grain];
    for (size_t i = begin; i < end; ++i)
      if (keep(i)) out[at++] = Index(i);
  });
  return out;
}

/// Sorts v by `less`, chunks at once then merged pairwise. The chunk bounds depend only on
/// v's size, so equal elements end in the same order whatever the thread count.
template <class T, class Less = std::less<>>
void parallelSort(std::vector<T>& v, Less less = {}) {
  constexpr size_t kGrain = size_t(1) << 16;
  const size_t n = v.size();
  parallelChunks(n, kGrain, [&](size_t begin, size_t end) { std::sort(v.begin() + begin, v.begin() + end, less); });
  for (size_t width = kGrain; width < n; width *= 2)
    parallelFor((n + 2 * width - 1) / (2 * width), 1, [&](size_t pair) {
      const size_t begin = pair * 2 * width, mid = std::min(n, begin + width), end = std::min(n, begin + 2 * width);
      std::inplace_merge(v.begin() + begin, v.begin() + mid, v.begin() + end, less);
    });
}

}  // namespace galm
