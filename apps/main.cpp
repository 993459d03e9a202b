// galm: the command line. This is the only place that catches every error: each is
// printed as one line "galm: <cause>" and mapped to the exit code of its kind
// (0 success, 2 usage, 3 bad input, 4 meshing failure, 5 internal error, 6 out of memory;
// `galm batch`: 1 when some job did not succeed).
#include <iostream>
#include <new>

#include "apps/Commands.h"
#include "common/Error.h"
#include "common/Version.h"

// Exit code of a run that ran out of memory (a batch job's limit, or the machine's).
constexpr int kOutOfMemoryExit = 6;

int main(int argc, char** argv) {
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
