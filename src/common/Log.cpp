#include "common/Log.h"

#include <cstdio>
#include <mutex>
#include <ostream>

#include "common/Memory.h"

namespace galm {

void Logger::info(const std::string& line) const {
  if (out_) *out_ << line << std::endl;
}

void Logger::warn(const std::string& line) const {
  if (out_) *out_ << "warning: " << line << std::endl;
}

namespace {
std::mutex& stageMutex() {
  static std::mutex m;
  return m;
}
std::string& lastStage() {
  static std::string s;
  return s;
}
}  // namespace

std::string lastStageStarted() {
  std::lock_guard<std::mutex> lock(stageMutex());
  return lastStage();
}

StageTimer::StageTimer(const Logger& log, std::string name)
    : log_(log), name_(std::move(name)), start_(std::chrono::steady_clock::now()) {
  std::lock_guard<std::mutex> lock(stageMutex());
  lastStage() = name_;
}

double StageTimer::seconds() const {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
}

double StageTimer::done(const std::string& summary) {
  double s = seconds();
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.2f s, peak %.0f MB", s, double(peakResidentBytes()) / 1e6);
  log_.info(name_ + ": " + summary + " (" + buf + ")");
  return s;
}

}  // namespace galm
