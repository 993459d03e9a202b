#pragma once
// Running the galm executable from a test: its exit code and everything it printed
// (stdout and stderr together). GALM_EXECUTABLE is defined by the test's CMake target.
#include <sys/wait.h>

#include <array>
#include <cstdio>
#include <string>

namespace galm::testing {

/// What one run of the command line gave.
struct CliRun {
  int code = -1;       ///< exit code (-1 if it did not exit normally)
  std::string output;  ///< stdout and stderr, interleaved
};

/// The exit code of a run that timeout(1) stopped at its time limit.
inline constexpr int kTimedOut = 124;

/// Runs `galm ARGS` through the shell and collects its output; with a time limit (seconds),
/// a run still going then is stopped and gives kTimedOut.
inline CliRun runGalm(const std::string& args, int timeLimitSeconds = 0) {
  CliRun r;
  const std::string limit =
      timeLimitSeconds > 0 ? "timeout -k 10 " + std::to_string(timeLimitSeconds) + " " : std::string();
  std::string cmd = limit + std::string(GALM_EXECUTABLE) + " " + args + " 2>&1";
  FILE* p = popen(cmd.c_str(), "r");
  std::array<char, 4096> buf;
  size_t n;
  while ((n = fread(buf.data(), 1, buf.size(), p)) > 0) r.output.append(buf.data(), n);
  int status = pclose(p);
  r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return r;
}

}  // namespace galm::testing
