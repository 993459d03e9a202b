#pragma once
/// \file HugePages.h
/// Transparent huge pages for the process's large blocks. A run of millions of tets touches
/// gigabytes of fresh memory (the mesh database's arrays, TetGen's pools, the bulk build's
/// sorts); on a machine in the kernel's "madvise" mode each 4 KB page of it costs a page
/// fault, and under a hypervisor a fault is slow: a fifth of the layer stage went there.
/// glibc advises huge pages for its heap and mapped blocks when its tunable
/// glibc.malloc.hugetlb is 1, and tunables are read only at process start.

#include <optional>
#include <string>

namespace galm {

/// The GLIBC_TUNABLES tunable that asks malloc for transparent huge pages.
inline constexpr const char* kHugePageTunable = "glibc.malloc.hugetlb";

/// The GLIBC_TUNABLES value to run with, given its current value (null: unset), the
/// kernel's THP mode (the bracketed word of /sys/kernel/mm/transparent_hugepage/enabled)
/// and whether the user opted out; nullopt when nothing is to change: the tunable is set
/// already (a user's own value, 0 included, is kept), the mode is not "madvise" ("always"
/// gives huge pages anyway, "never" none) or the user opted out.
std::optional<std::string> hugePageTunables(const char* current, const std::string& thpMode, bool optedOut);

/// Re-executes this program (/proc/self/exe, the same argv and environment) with
/// GLIBC_TUNABLES as hugePageTunables gives it (GALM_NO_HUGE_PAGES set: opted out), if it
/// gives one. Call first thing in main, before any thread exists. Returns only when nothing is to be done or exec failed (then the run
/// goes on with small pages: the mesh is the same either way).
void useHugePages(char** argv);

}  // namespace galm
