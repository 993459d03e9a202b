#include "batch/Ledger.h"

#include <fcntl.h>
#include <openssl/evp.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>
#include <nlohmann/json.hpp>

#include "common/Error.h"
#include "common/Version.h"

namespace galm::batch {

namespace {

constexpr const char* kStatusNames[] = {"ok", "failed", "timeout", "out-of-memory", "crashed", "skipped"};

// Feeds a file's bytes (or, if it cannot be read, a marker) to the digest.
void hashFile(EVP_MD_CTX* ctx, const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  const std::string head = path.empty() ? "none\n" : in ? "file\n" : "unreadable\n";
  EVP_DigestUpdate(ctx, head.data(), head.size());
  char buffer[1 << 16];
  while (in) {
    in.read(buffer, sizeof buffer);
    if (in.gcount() > 0) EVP_DigestUpdate(ctx, buffer, size_t(in.gcount()));
  }
}

}  // namespace

const char* nameOf(Status s) { return kStatusNames[int(s)]; }

Status statusOf(const std::string& name) {
  for (int i = 0; i < 6; ++i)
    if (name == kStatusNames[i]) return Status(i);
  return Status::Failed;
}

std::string inputHash(const Job& job) {
  std::unique_ptr<EVP_MD_CTX, decltype(&EVP_MD_CTX_free)> ctx(EVP_MD_CTX_new(), &EVP_MD_CTX_free);
  if (!ctx || EVP_DigestInit_ex(ctx.get(), EVP_sha256(), nullptr) != 1)
    throw Error(ErrorKind::Internal, "batch: SHA-256 is not available from libcrypto");
  const std::string version = std::string("galm ") + kVersion + "\n";
  EVP_DigestUpdate(ctx.get(), version.data(), version.size());
  hashFile(ctx.get(), job.model);
  hashFile(ctx.get(), job.attrib);
  for (const std::string& a : meshArguments(job)) {
    const std::string word = a + '\n';
    EVP_DigestUpdate(ctx.get(), word.data(), word.size());
  }
  unsigned char digest[EVP_MAX_MD_SIZE];
  unsigned int n = 0;
  EVP_DigestFinal_ex(ctx.get(), digest, &n);
  std::string hex;
  char two[3];
  for (unsigned int i = 0; i < n; ++i) {
    std::snprintf(two, sizeof two, "%02x", digest[i]);
    hex += two;
  }
  return hex;
}

std::optional<Entry> entryOfJson(const std::string& line) {
  const nlohmann::json j = nlohmann::json::parse(line, nullptr, false);
  if (j.is_discarded() || !j.is_object() || !j.contains("name") || !j.contains("hash")) return std::nullopt;
  Entry e;
  e.name = j.value("name", "");
  e.hash = j.value("hash", "");
  e.status = statusOf(j.value("status", "failed"));
  e.exitCode = j.value("exit_code", 0);
  e.reason = j.value("reason", "");
  e.seconds = j.value("seconds", 0.0);
  e.peakMemoryBytes = j.value("peak_memory_bytes", std::uint64_t(0));
  e.timeoutSeconds = j.value("timeout", 0.0);
  e.memoryBytes = j.value("memory", std::uint64_t(0));
  e.inputsTime = j.value("inputs_time", std::int64_t(0));
  return e;
}

std::string toJsonLine(const Entry& e) {
  const nlohmann::json j = {{"name", e.name},         {"hash", e.hash},
                            {"status", nameOf(e.status)}, {"exit_code", e.exitCode},
                            {"reason", e.reason},     {"seconds", e.seconds},
                            {"peak_memory_bytes", e.peakMemoryBytes},
                            {"timeout", e.timeoutSeconds}, {"memory", e.memoryBytes},
                            {"inputs_time", e.inputsTime}};
  return j.dump();
}

std::map<std::string, Entry> readLedger(const std::string& path) {
  std::map<std::string, Entry> out;
  std::ifstream in(path);
  std::string line;
  while (std::getline(in, line))
    if (std::optional<Entry> e = entryOfJson(line)) out[e->name] = *e;
  return out;
}

void appendLedger(const std::string& path, const Entry& e) {
  const std::string line = toJsonLine(e) + "\n";
  // One write(2) of the whole line to a file opened for appending: a line is never split
  // between two writers, and fsync keeps it through a crash of the machine.
  const int fd = ::open(path.c_str(), O_WRONLY | O_CREAT | O_APPEND | O_CLOEXEC, 0644);
  if (fd < 0) throwInput(path + ": cannot write the batch ledger");
  const ssize_t written = ::write(fd, line.data(), line.size());
  ::fsync(fd);
  ::close(fd);
  if (written != ssize_t(line.size())) throwInput(path + ": cannot write the batch ledger");
}

std::int64_t inputsTime(const Job& job) {
  std::int64_t latest = 0;
  for (const std::string& f : {job.model, job.attrib}) {
    std::error_code ec;
    if (f.empty()) continue;
    const auto t = std::filesystem::last_write_time(f, ec);
    // In system time: the file clock's epoch may make today negative.
    if (!ec)
      latest = std::max<std::int64_t>(
          latest, std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::file_clock::to_sys(t).time_since_epoch()).count());
  }
  return latest;
}

bool isDone(const Job& job, const std::string& hash, const std::map<std::string, Entry>& done) {
  const auto it = done.find(job.name);
  if (it == done.end() || it->second.hash != hash || it->second.inputsTime != inputsTime(job)) return false;
  const Entry& e = it->second;
  if (e.status == Status::Ok) return true;
  // A failure on a limit is tried again once the limit changed.
  return e.timeoutSeconds == job.timeoutSeconds && e.memoryBytes == job.memoryBytes;
}

}  // namespace galm::batch
