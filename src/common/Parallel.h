#pragma once
/// \file Parallel.h
/// Threads for independent work, with results that do not depend on the thread count:
/// work is cut into chunks whose bounds depend only on the problem size, each chunk writes
/// only its own slots or its own buffer, and results are joined in chunk order. TBB
/// (already in the process through OCCT) runs the chunks.

#include <cstddef>
#include <functional>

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

/// Calls body(i) for every i in [0, n), possibly on several threads at once.
template <class Body>
void parallelFor(size_t n, size_t grain, const Body& body) {
  parallelChunks(n, grain, [&](size_t begin, size_t end) {
    for (size_t i = begin; i < end; ++i) body(i);
  });
}

}  // namespace galm
