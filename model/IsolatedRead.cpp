// Reading and conforming a CAD file in a child process. OCCT's STEP and IGES translators
// dereference null handles on some corrupt files (a flipped byte in an entity reference is
// enough) and take the process down with a segmentation fault. A crash in a forked child is
// only an exit status to the parent, which turns it into one clean input error; on success
// the child sends the conformed shape (OCCT's binary format, exact doubles, shared
// sub-shapes kept) and its names (as indices into the shape's sub-shape map) through a pipe.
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
#include <sstream>
#include <string>
#include <vector>

#include <BRep_Builder.hxx>
#include <BinTools.hxx>
#include <Standard_Failure.hxx>
#include <TopExp.hxx>
#include <TopExp_Explorer.hxx>
#include <TopTools_IndexedMapOfShape.hxx>
#include <TopoDS_Compound.hxx>

#include "model/ModelImpl.h"

namespace galm::model {

namespace {

// ---- the message: little-endian fixed-width integers and length-prefixed strings -------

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
  std::string rest() const { return data_.substr(pos_); }

 private:
  void need(size_t n) const {
    GALM_CHECK(pos_ + n <= data_.size(), "the model reader's message from its child process is cut short");
  }
  const std::string& data_;
  size_t pos_ = 0;
};

// Message kinds (the first byte).
constexpr char kDone = 'S', kFailed = 'E';

// A named shape, as the child sends it: a sub-shape of the result (its index in the map),
// or a group (a compound naming what it holds: the indices of its solids or faces).
std::string encodeResult(const ConformResult& r) {
  TopTools_IndexedMapOfShape map;
  TopExp::MapShapes(r.shape, map);
  std::string out(1, kDone);
  putU32(out, uint32_t(r.warnings.size()));
  for (const std::string& w : r.warnings) putString(out, w);
  std::string names;
  uint32_t count = 0;
  for (const NamedShape& n : r.names) {
    if (n.shape.IsNull()) continue;
    const TopAbs_ShapeEnum type = n.shape.ShapeType();
    const bool direct = type == TopAbs_VERTEX || type == TopAbs_EDGE || type == TopAbs_FACE || type == TopAbs_SOLID;
    std::vector<uint32_t> members;
    if (direct) {
      if (const int i = map.FindIndex(n.shape); i > 0) members.push_back(uint32_t(i));
    } else if (type != TopAbs_SHELL) {  // a shell's name never names its faces (assignNames)
      const TopAbs_ShapeEnum of = TopExp_Explorer(n.shape, TopAbs_SOLID).More() ? TopAbs_SOLID : TopAbs_FACE;
      for (TopExp_Explorer ex(n.shape, of); ex.More(); ex.Next())
        if (const int i = map.FindIndex(ex.Current()); i > 0) members.push_back(uint32_t(i));
    }
    if (members.empty()) continue;
    putString(names, n.name);
    putU32(names, direct ? 0 : 1);
    putU32(names, uint32_t(members.size()));
    for (uint32_t m : members) putU32(names, m);
    ++count;
  }
  putU32(out, count);
  out += names;
  std::ostringstream shape(std::ios::binary);
  BinTools::Write(r.shape, shape, Standard_True, Standard_False, BinTools_FormatVersion_CURRENT);
  out += shape.str();
  return out;
}

ConformResult decodeResult(const std::string& message) {
  Cursor in(message);
  ConformResult r;
  const uint32_t nWarnings = in.u32();
  for (uint32_t i = 0; i < nWarnings; ++i) r.warnings.push_back(in.string());
  struct Named {
    std::string name;
    bool direct;
    std::vector<uint32_t> members;
  };
  std::vector<Named> named(in.u32());
  for (Named& n : named) {
    n.name = in.string();
    n.direct = in.u32() == 0;
    n.members.resize(in.u32());
    for (uint32_t& m : n.members) m = in.u32();
  }
  std::istringstream shape(in.rest(), std::ios::binary);
  BinTools::Read(r.shape, shape);
  TopTools_IndexedMapOfShape map;
  TopExp::MapShapes(r.shape, map);
  BRep_Builder builder;
  for (const Named& n : named) {
    for (uint32_t m : n.members)
      GALM_CHECK(m >= 1 && int(m) <= map.Extent(), "a name from the reader's child process names no sub-shape");
    if (n.direct) {
      r.names.push_back({map(int(n.members[0])), n.name});
      continue;
    }
    TopoDS_Compound group;
    builder.MakeCompound(group);
    for (uint32_t m : n.members) builder.Add(group, map(int(m)));
    r.names.push_back({group, n.name});
  }
  return r;
}

// The child: read, conform, send, and leave without running the parent's exit handlers.
[[noreturn]] void runChild(int fd, const std::string& path, const LoadOptions& options) {
  std::string message;
  try {
    message = encodeResult(readAndConform(path, options));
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
  // In this process, the shape still goes through the binary image, so that both ways make
  // the same model to the last bit (the image rounds some derived values OCCT recomputes).
  if (!fork) return decodeResult(encodeResult(readAndConform(path, options)).substr(1));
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
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0 || message.empty())
    throwInput(path + ": the CAD reader's child process ended without an answer (exit status " +
               std::to_string(WIFEXITED(status) ? WEXITSTATUS(status) : -1) + ")");
  if (message[0] == kFailed) {
    const std::string body = message.substr(1);
    Cursor err(body);
    const uint32_t kind = err.u32();
    const std::string text = err.string();
    throw Error(kind <= uint32_t(ErrorKind::Internal) ? ErrorKind(kind) : ErrorKind::Internal, text);
  }
  GALM_CHECK(message[0] == kDone, "the model reader's child process sent an unknown message");
  return decodeResult(message.substr(1));
}

}  // namespace galm::model
