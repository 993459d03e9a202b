#pragma once
/// \file Memory.h
/// The process's memory, as the stage lines and the benchmarks report it.

#include <cstddef>

namespace galm {

/// The largest resident set size of this process so far, in bytes (Linux: VmHWM; 0 where
/// the system does not say).
size_t peakResidentBytes();

}  // namespace galm
