#include "surface/GmshSession.h"

#include <gmsh.h>

#include <exception>
#include <mutex>
#include <vector>

#include "common/Error.h"

namespace galm::surface {

namespace {
std::mutex& gmshMutex() {
  static std::mutex m;
  return m;
}

void initialiseOnce() {
  static std::once_flag once;
  std::call_once(once, [] {
    gmsh::initialize(0, nullptr, /*readConfigFiles=*/false);
    // Gmsh is finalized once, at process exit; sessions only clear the model, except after
    // a failure (see the destructor).
    std::atexit([] { gmsh::finalize(); });
  });
}
}  // namespace

struct GmshSession::Lock {
  std::unique_lock<std::mutex> guard{gmshMutex()};
  int exceptionsAtStart = std::uncaught_exceptions();
  size_t seen = 0;  // log lines already inspected by throwIfGmshFailed
};

GmshSession::GmshSession() : lock_(std::make_unique<Lock>()) {
  initialiseOnce();
  gmsh::option::setNumber("General.Terminal", 0);
  gmsh::clear();
  gmsh::option::setNumber("General.Verbosity", 2);
  // Import OCCT shapes exactly as the model layer built them: no healing or re-orientation
  // behind the model's back, or entity tags and face orientations would no longer match.
  gmsh::option::setNumber("Geometry.OCCAutoFix", 0);
  gmsh::option::setNumber("Geometry.OCCFixDegenerated", 0);
  gmsh::option::setNumber("Geometry.OCCFixSmallEdges", 0);
  gmsh::option::setNumber("Geometry.OCCFixSmallFaces", 0);
  gmsh::option::setNumber("Geometry.OCCSewFaces", 0);
  gmsh::option::setNumber("Geometry.OCCMakeSolids", 0);
  gmsh::option::setNumber("Geometry.OCCImportLabels", 0);
  gmsh::logger::start();
}

GmshSession::~GmshSession() {
  try {
    gmsh::logger::stop();
    if (std::uncaught_exceptions() > lock_->exceptionsAtStart) {
      // An exception is leaving the session: Gmsh may have been interrupted inside a
      // reader or mesher that holds its internal busy flag ("I'm busy! Ask me that
      // later"), which gmsh::clear() does not release. Only a full restart does.
      gmsh::finalize();
      gmsh::initialize(0, nullptr, /*readConfigFiles=*/false);
      gmsh::option::setNumber("General.Terminal", 0);
    }
    gmsh::clear();
  } catch (...) {
    // A destructor must not throw; Gmsh's state is reset by the next session anyway.
  }
}

void GmshSession::throwIfGmshFailed(const std::string& context) const {
  std::vector<std::string> log;
  gmsh::logger::get(log);
  std::string first;
  for (size_t i = lock_->seen; i < log.size(); ++i)
    if (log[i].rfind("Error", 0) == 0 && first.empty()) first = log[i].substr(log[i].find(':') + 1);
  lock_->seen = log.size();
  if (!first.empty()) {
    while (!first.empty() && first.front() == ' ') first.erase(first.begin());
    throwMeshing(context + ": Gmsh: " + first);
  }
}

std::vector<std::string> GmshSession::takeWarnings() const {
  std::vector<std::string> log, warnings;
  gmsh::logger::get(log);
  for (const std::string& line : log)
    if (line.rfind("Warning", 0) == 0) {
      std::string w = line.substr(line.find(':') + 1);
      while (!w.empty() && w.front() == ' ') w.erase(w.begin());
      warnings.push_back(w);
    }
  return warnings;
}

}  // namespace galm::surface
