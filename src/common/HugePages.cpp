// Re-exec with glibc's huge-page tunable (HugePages.h).
#include "common/HugePages.h"

#include <unistd.h>

#include <cstdlib>
#include <fstream>
#include <string>

namespace galm {

namespace {

// The kernel's THP mode, as the bracketed word of its setting ("always", "madvise", "never").
std::string transparentHugePageMode() {
  std::ifstream in("/sys/kernel/mm/transparent_hugepage/enabled");
  std::string line;
  if (!std::getline(in, line)) return "";
  const size_t open = line.find('['), close = line.find(']');
  return open == std::string::npos || close == std::string::npos ? "" : line.substr(open + 1, close - open - 1);
}

}  // namespace

std::optional<std::string> hugePageTunables(const char* current, const std::string& thpMode, bool optedOut) {
  const std::string now = current ? current : "";
  if (optedOut || now.find(kHugePageTunable) != std::string::npos || thpMode != "madvise") return std::nullopt;
  return (now.empty() ? "" : now + ":") + kHugePageTunable + "=1";
}

void useHugePages(char** argv) {
  const char* tunables = std::getenv("GLIBC_TUNABLES");
  const bool wasSet = tunables != nullptr;
  const std::string before = wasSet ? tunables : "";  // copied: setenv may free what getenv gave
  const std::optional<std::string> value =
      hugePageTunables(tunables, transparentHugePageMode(), std::getenv("GALM_NO_HUGE_PAGES") != nullptr);
  if (!value || setenv("GLIBC_TUNABLES", value->c_str(), 1) != 0) return;
  execv("/proc/self/exe", argv);
  // exec failed (no /proc, say): go on as we are, without the tunable in the environment,
  // so that children do not inherit a setting this process does not have.
  if (wasSet) setenv("GLIBC_TUNABLES", before.c_str(), 1);
  else unsetenv("GLIBC_TUNABLES");
}

}  // namespace galm
