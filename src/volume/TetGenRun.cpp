#include "volume/TetGenRun.h"

#include <tetgen.h>

#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <csignal>
#include <cstdint>
#include <cstring>

#include "common/Error.h"

namespace galm::volume {

std::string tetgenMessage(int code) {
  switch (code) {
    case 1: return "out of memory";
    case 2: return "internal error in TetGen";
    case 3: return "the surface mesh intersects itself";
    case 4: return "a feature is smaller than TetGen's tolerance (very short edge or thin gap)";
    case 5: return "two boundary faces are too close to each other (nearly self-intersecting)";
    case 10: return "TetGen rejected the input surface mesh";
    default: return "TetGen failed with code " + std::to_string(code);
  }
}

namespace {

// Writes all of `n` bytes (the child's side of the pipe); false if the pipe broke.
bool writeAll(int fd, const void* data, size_t n) {
  const char* p = static_cast<const char*>(data);
  while (n > 0) {
    const ssize_t k = ::write(fd, p, n);
    if (k < 0 && errno == EINTR) continue;
    if (k <= 0) return false;
    p += k;
    n -= size_t(k);
  }
  return true;
}

// Reads exactly `n` bytes; false at an early end of the pipe.
bool readAll(int fd, void* data, size_t n) {
  char* p = static_cast<char*>(data);
  while (n > 0) {
    const ssize_t k = ::read(fd, p, n);
    if (k < 0 && errno == EINTR) continue;
    if (k <= 0) return false;
    p += k;
    n -= size_t(k);
  }
  return true;
}

// The child: tetrahedralize, then send a status, its time, the counts and the arrays.
[[noreturn]] void runChild(const std::string& switches, tetgenio& in, int fd) {
  tetgenio out;
  std::vector<char> sw(switches.begin(), switches.end());
  sw.push_back('\0');
  int32_t status = 0;
  const auto start = std::chrono::steady_clock::now();
  try {
    tetrahedralize(sw.data(), &in, &out);
  } catch (int code) {
    status = code == 0 ? 2 : code;
  } catch (...) {
    status = 1;  // bad_alloc: out of memory
  }
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  const int64_t points = status == 0 ? out.numberofpoints : 0;
  const int64_t tets = status == 0 ? out.numberoftetrahedra : 0;
  bool ok = writeAll(fd, &status, sizeof status) && writeAll(fd, &seconds, sizeof seconds) &&
            writeAll(fd, &points, sizeof points) &&
            writeAll(fd, &tets, sizeof tets);
  if (ok && points > 0) ok = writeAll(fd, out.pointlist, size_t(points) * 3 * sizeof(REAL));
  if (ok && tets > 0) {
    ok = writeAll(fd, out.tetrahedronlist, size_t(tets) * 4 * sizeof(int));
    ok = ok && writeAll(fd, out.neighborlist, size_t(tets) * 4 * sizeof(int));
  }
  ::close(fd);
  ::_exit(ok ? 0 : 1);  // no atexit handlers, no destructors of the parent's objects
}

}  // namespace

TetGenOutput runTetGen(const std::string& switches, tetgenio& in) {
  static_assert(sizeof(REAL) == sizeof(double), "TetGen's REAL is double");
  int fds[2];
  if (::pipe(fds) != 0) throwMeshing(std::string("volume: cannot start TetGen (pipe: ") + std::strerror(errno) + ")");
  const pid_t pid = ::fork();
  if (pid < 0) {
    ::close(fds[0]);
    ::close(fds[1]);
    throwMeshing(std::string("volume: cannot start TetGen (fork: ") + std::strerror(errno) + ")");
  }
  if (pid == 0) {
    ::close(fds[0]);
    runChild(switches, in, fds[1]);
  }
  ::close(fds[1]);
  TetGenOutput out;
  int32_t status = -1;
  int64_t points = 0, tets = 0;
  bool ok = readAll(fds[0], &status, sizeof status) && readAll(fds[0], &out.seconds, sizeof out.seconds) &&
            readAll(fds[0], &points, sizeof points) &&
            readAll(fds[0], &tets, sizeof tets);
  if (ok && status == 0) {
    out.points.resize(size_t(points) * 3);
    out.tets.resize(size_t(tets) * 4);
    out.neighbours.resize(size_t(tets) * 4);
    ok = readAll(fds[0], out.points.data(), out.points.size() * sizeof(double)) &&
         readAll(fds[0], out.tets.data(), out.tets.size() * sizeof(int)) &&
         readAll(fds[0], out.neighbours.data(), out.neighbours.size() * sizeof(int));
  }
  ::close(fds[0]);
  int wstatus = 0;
  while (::waitpid(pid, &wstatus, 0) < 0 && errno == EINTR) {
  }
  if (WIFSIGNALED(wstatus))
    throwMeshing("volume: TetGen (" + switches + ") crashed with signal " + std::to_string(WTERMSIG(wstatus)) +
                 " (" + strsignal(WTERMSIG(wstatus)) +
                 ") on this boundary: it is self-intersecting or nearly degenerate (TetGen -d lists the faces that cross)");
  if (!ok || !WIFEXITED(wstatus) || WEXITSTATUS(wstatus) != 0)
    throwMeshing("volume: TetGen (" + switches + ") ended without its output");
  if (status != 0) throwMeshing("volume: TetGen (" + switches + "): " + tetgenMessage(status));
  return out;
}

}  // namespace galm::volume
