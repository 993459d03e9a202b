// Reading and conforming a CAD file in a child process first. OCCT's STEP and IGES
// translators dereference null handles on some corrupt files (a flipped byte in an entity
// reference is enough) and take the process down with a segmentation fault. A crash in a
// forked child is only an exit status to the parent, which turns it into one clean input
// error, and an error in the child comes back as the same Error. Only when the child read
// the file does the parent read it itself: the reading is deterministic (same code, same
// input, the same process state the child started from), so it succeeds again, and the
// model is exactly the one an in-process read makes. (Sending the shape back through OCCT's
// binary format was tried: it rounds derived values OCCT recomputes, and the perturbed
// models meshed differently, once with a flat tet the original did not have.) The price is
// reading twice; reading is a small part of a meshing run.
//
// Why a child process and not OSD::SetSignal: OCCT's signal-to-exception conversion needs
// OCC_CATCH_SIGNALS compiled into every try block on the way (Debian's OCCT has none in its
// readers) and a fault leaves the reader's heap and statics in an unknown state; a child
// process's state goes away with it.

#include <sys/types.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <iostream>
#include <string>
#include <vector>

#include <Standard_Failure.hxx>

#include "model/ModelImpl.h"

namespace galm::model {

namespace {

// ---- the child's error message: its kind and text, little-endian, length-prefixed ------

void putU32(std::string& out, uint32_t v) {
  for (int i = 0; i < 4; ++i) out.push_back(char((v >> (8 * i)) & 0xFF));
}
void putString(std::string& out, const std::string& s) {
  putU32(out, uint32_t(s.size()));
  out += s;
}

class Cursor {
 public:
  explicit Cursor(const std::string& data) : data_(data) {}
  uint32_t u32() {
    need(4);
    uint32_t v = 0;
    for (int i = 0; i < 4; ++i) v |= uint32_t(uint8_t(data_[pos_ + size_t(i)])) << (8 * i);
    pos_ += 4;
    return v;
  }
  std::string string() {
    const uint32_t n = u32();
    need(n);
    std::string s = data_.substr(pos_, n);
    pos_ += n;
    return s;
  }

 private:
  void need(size_t n) const {
    GALM_CHECK(pos_ + n <= data_.size(), "the model reader's message from its child process is cut short");
  }
  const std::string& data_;
  size_t pos_ = 0;
};

// Message kinds (the first byte).
constexpr char kFailed = 'E';

// The child: read and conform, send the error if there is one, and leave without running
// the parent's exit handlers.
[[noreturn]] void runChild(int fd, const std::string& path, const LoadOptions& options) {
  std::string message;
  try {
    (void)readAndConform(path, options);
  } catch (const Error& e) {
    message = std::string(1, kFailed);
    putU32(message, uint32_t(e.kind()));
    putString(message, e.what());
  } catch (const Standard_Failure& f) {
    message = std::string(1, kFailed);
    putU32(message, uint32_t(ErrorKind::Input));
    putString(message, path + ": reading failed: OCCT " + std::string(f.DynamicType()->Name()) +
                           (f.GetMessageString() ? std::string(" (") + f.GetMessageString() + ")" : ""));
  } catch (const std::exception& e) {
    message = std::string(1, kFailed);
    putU32(message, uint32_t(ErrorKind::Internal));
    putString(message, path + ": reading failed: " + e.what());
  }
  size_t done = 0;
  while (done < message.size()) {
    const ssize_t n = ::write(fd, message.data() + done, message.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) _exit(2);
    done += size_t(n);
  }
  _exit(0);
}

std::string signalName(int sig) {
  switch (sig) {
    case SIGSEGV: return "SIGSEGV, a segmentation fault";
    case SIGABRT: return "SIGABRT, an abort";
    case SIGBUS: return "SIGBUS";
    case SIGFPE: return "SIGFPE";
    case SIGILL: return "SIGILL";
    case SIGKILL: return "SIGKILL (out of memory?)";
    default: return "signal " + std::to_string(sig);
  }
}

}  // namespace

ConformResult readAndConform(const std::string& path, const LoadOptions& options) {
  ReadResult read = readShapeFile(path);
  ConformResult r = conformShape(read.shape, std::move(read.names), options, path);
  r.warnings = std::move(read.warnings);
  return r;
}

ConformResult readAndConformInChild(const std::string& path, const LoadOptions& options, bool fork) {
  if (!fork) return readAndConform(path, options);
  int fds[2];
  if (::pipe(fds) != 0) throwInput(path + ": cannot read the model in a child process: pipe: " + std::strerror(errno));
  // Whatever the parent buffered must not be written twice (the child leaves by _exit, but
  // a crash report or OCCT may flush stdio).
  std::fflush(nullptr);
  std::cout.flush();
  std::cerr.flush();
  const pid_t pid = ::fork();
  if (pid < 0) {
    ::close(fds[0]), ::close(fds[1]);
    throwInput(path + ": cannot read the model in a child process: fork: " + std::strerror(errno));
  }
  if (pid == 0) {
    ::close(fds[0]);
    runChild(fds[1], path, options);
  }
  ::close(fds[1]);
  std::string message;
  char buf[1 << 16];
  for (;;) {
    const ssize_t n = ::read(fds[0], buf, sizeof buf);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) break;
    message.append(buf, size_t(n));
  }
  ::close(fds[0]);
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  if (WIFSIGNALED(status))
    throwInput(path + ": the CAD reader crashed on this file (" + signalName(WTERMSIG(status)) +
               " in OCCT): it is corrupt, truncated or holds entities OCCT cannot translate");
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0)
    throwInput(path + ": the CAD reader's child process failed (exit status " +
               std::to_string(WIFEXITED(status) ? WEXITSTATUS(status) : -1) + ")");
  if (!message.empty()) {
    GALM_CHECK(message[0] == kFailed, "the model reader's child process sent an unknown message");
    const std::string body = message.substr(1);
    Cursor err(body);
    const uint32_t kind = err.u32();
    const std::string text = err.string();
    throw Error(kind <= uint32_t(ErrorKind::Internal) ? ErrorKind(kind) : ErrorKind::Internal, text);
  }
  return readAndConform(path, options);  // it read in the child, so it reads here
}

}  // namespace galm::model
