#pragma once
/// \file Log.h
/// A logging sink passed to the stages (no global logger), and a stage timer that prints one
/// progress line per stage with its wall time.

#include <chrono>
#include <iosfwd>
#include <string>

namespace galm {

/// Where progress and warnings go. Default: nowhere (quiet); the command line passes stderr.
class Logger {
 public:
  /// A logger writing to `out` (nullptr: discard everything).
  explicit Logger(std::ostream* out = nullptr) : out_(out) {}
  /// Prints an informational line.
  void info(const std::string& line) const;
  /// Prints a warning line, prefixed "warning: ".
  void warn(const std::string& line) const;
  /// True if lines go anywhere.
  bool enabled() const { return out_ != nullptr; }

 private:
  std::ostream* out_;
};

/// Times one stage; `done(summary)` prints "stage: summary (1.23 s, peak 456 MB)", the peak
/// being the process's largest resident size so far (so the stage where it grows shows). Its destructor prints
/// nothing, so a failed stage reports only its error.
class StageTimer {
 public:
  /// Starts timing stage `name` and prints "name ..." when the logger is enabled.
  StageTimer(const Logger& log, std::string name);
  /// Seconds since construction.
  double seconds() const;
  /// Prints the stage's closing progress line with its time and returns the seconds.
  double done(const std::string& summary);

 private:
  const Logger& log_;
  std::string name_;
  std::chrono::steady_clock::time_point start_;
};

/// The name of the stage a StageTimer last started in this process ("" before any), for the
/// command line's last-resort report when a library aborts the process mid-stage.
std::string lastStageStarted();

}  // namespace galm
