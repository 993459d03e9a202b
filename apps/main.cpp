// galm: the command line. This is the only place that catches every error: each is
// printed as one line "galm: <cause>" and mapped to the exit code of its kind
// (0 success, 2 usage, 3 bad input, 4 meshing failure, 5 internal error, 6 out of memory;
// `galm batch`: 1 when some job did not succeed).
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <iostream>
#include <string>
#include <new>

#include "apps/Commands.h"
#include "common/Error.h"
#include "common/HugePages.h"
#include "common/Log.h"
#include "common/Version.h"

// Exit code of a run that ran out of memory (a batch job's limit, or the machine's).
constexpr int kOutOfMemoryExit = 6;

namespace {

// Gmsh meshes faces inside an OpenMP parallel loop, and some of its meshers throw (a
// std::string) on a face they cannot mesh: an exception cannot leave an OpenMP region, so
// the C++ runtime calls std::terminate. That is a meshing failure on this input, not a
// crash: one line naming the model and the stage, exit 4. Anything else that ends here is
// an internal error (exit 5). No output file exists yet: galm writes its files at the end,
// each through a temporary name.
[[noreturn]] void onTerminate() {
  std::string what = "an exception of unknown type";
  bool gmsh = false;
  if (std::exception_ptr e = std::current_exception()) {
    try {
      std::rethrow_exception(e);
    } catch (const std::string& s) {  // Gmsh's exception type
      what = s;
      gmsh = true;
    } catch (const std::exception& x) {
      what = x.what();
    } catch (...) {
    }
  }
  const std::string input = galm::apps::currentInput(), stage = galm::lastStageStarted();
  const std::string where = (input.empty() ? "" : input + ": ") + (stage.empty() ? "" : stage + ": ");
  if (gmsh) {
    std::fprintf(stderr, "galm: error: %sGmsh failed with '%s' and could not recover (a face it cannot mesh: is the model corrupt?)\n",
                 where.c_str(), what.c_str());
    std::_Exit(galm::exitCodeOf(galm::ErrorKind::Meshing));
  }
  std::fprintf(stderr, "galm: internal error: %suncaught: %s\n", where.c_str(), what.c_str());
  std::_Exit(galm::exitCodeOf(galm::ErrorKind::Internal));
}

}  // namespace

int main(int argc, char** argv) {
  galm::useHugePages(argv);  // first: it may re-exec the process
  std::set_terminate(onTerminate);
  CLI::App app{"galm: CAD-integrated anisotropic tetrahedral mesher"};
  app.require_subcommand(1);
  app.set_version_flag("--version", std::string("galm ") + galm::kVersion);
  galm::apps::Command mesh = galm::apps::addMeshCommand(app);
  galm::apps::Command check = galm::apps::addCheckCommand(app);
  galm::apps::Command attrib = galm::apps::addAttribCommand(app);
  galm::apps::Command thicken = galm::apps::addThickenCommand(app);
  galm::apps::Command batch = galm::apps::addBatchCommand(app);
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    std::cerr << "galm: " << e.what() << " (see galm --help)" << std::endl;
    return galm::exitCodeOf(galm::ErrorKind::Usage);
  }
  try {
    for (CLI::App* sub : app.get_subcommands()) {
      if (sub->get_name() == "mesh") return mesh();
      if (sub->get_name() == "check") return check();
      if (sub->get_name() == "attrib") return attrib();
      if (sub->get_name() == "thicken") return thicken();
      if (sub->get_name() == "batch") return batch();
    }
    return galm::exitCodeOf(galm::ErrorKind::Usage);
  } catch (const galm::Error& e) {
    std::cerr << "galm: " << (e.kind() == galm::ErrorKind::Usage ? "" : "error: ") << e.what()
              << std::endl;
    return galm::exitCodeOf(e.kind());
  } catch (const std::bad_alloc&) {
    // Its own code, so that a batch tells a job over its memory limit from a bug.
    std::cerr << "galm: error: out of memory" << std::endl;
    return kOutOfMemoryExit;
  } catch (const std::exception& e) {
    std::cerr << "galm: internal error: " << e.what() << std::endl;
    return galm::exitCodeOf(galm::ErrorKind::Internal);
  } catch (const std::string& what) {  // Gmsh's API throws its last error as a string
    std::cerr << "galm: internal error: " << what << std::endl;
    return galm::exitCodeOf(galm::ErrorKind::Internal);
  } catch (...) {
    std::cerr << "galm: internal error: an exception of unknown type" << std::endl;
    return galm::exitCodeOf(galm::ErrorKind::Internal);
  }
}
