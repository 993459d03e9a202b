#pragma once
/// \file Memory.h
/// The process's memory, as the stage lines and the benchmarks report it.

#include <cstddef>
#include <iterator>

namespace galm {

/// The largest resident set size of this process so far, in bytes (Linux: VmHWM; 0 where
/// the system does not say).
size_t peakResidentBytes();

/// Faults in the pages of [begin, begin + bytes) that lie wholly inside it, on the threads
/// parallel work may use (Parallel.h), without changing what the memory holds. For memory
/// about to be filled by one thread: under a hypervisor a first touch of a page costs what
/// the host's own fault costs (1.3 s/GB here), and two threads fault it 1.9x as fast as
/// one. A no-op where the kernel cannot (Linux before 5.14, other systems).
void prefault(void* begin, size_t bytes);

/// v.resize(n) (or v.resize(n, value)), with the new elements' pages faulted in on all
/// threads first (prefault): for a large vector one thread would first-touch as it fills.
template <class Vector, class... Value>
void resizePrefaulted(Vector& v, size_t n, const Value&... value) {
  if (n > v.capacity()) v.reserve(n);
  if (n > v.size()) prefault(v.data() + v.size(), (n - v.size()) * sizeof(*v.data()));
  v.resize(n, value...);
}

/// v.reserve(n), with the pages its elements are copied into faulted in on all threads
/// first: a vector that grows copies what it holds into fresh pages, on one thread.
template <class Vector>
void reservePrefaulted(Vector& v, size_t n) {
  if (n <= v.capacity()) return;
  Vector grown;
  grown.reserve(n);
  prefault(grown.data(), v.size() * sizeof(*v.data()));
  grown.insert(grown.end(), std::make_move_iterator(v.begin()), std::make_move_iterator(v.end()));
  v.swap(grown);
}

}  // namespace galm
