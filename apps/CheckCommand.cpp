#include <iostream>

#include "apps/Commands.h"
#include "common/Error.h"
#include "io/QualityReport.h"
#include "mesh/Verify.h"
#include "surface/MshFile.h"

namespace galm::apps {

namespace {

struct CheckArgs {
  std::string input;
  bool json = false;
};

// Exit code 1 means "read fine, but the mesh is not valid" (inverted elements or broken
// adjacency), so that batch scripts can tell a bad mesh from a bad file (3).
int runCheck(const CheckArgs& a) {
  surface::MshContents contents = surface::readMsh(a.input);
  io::QualityReport report = io::computeQualityReport(contents.mesh);
  mesh::VerifyReport verified = mesh::verify(contents.mesh);
  if (a.json) {
    std::cout << io::toJson(report) << std::endl;
  } else {
    std::cout << a.input << "\n" << io::toText(report);
    std::cout << (verified.ok() ? "verify: valid\n" : "verify: INVALID\n" + verified.summary());
  }
  return report.inverted == 0 && verified.ok() ? 0 : 1;
}

}  // namespace

Command addCheckCommand(CLI::App& app) {
  auto args = std::make_shared<CheckArgs>();
  CLI::App* sub = app.add_subcommand("check", "Report the validity and quality of a mesh file");
  sub->add_option("mesh", args->input, "Mesh file (.msh)")->required();
  sub->add_flag("--json", args->json, "Print the report as JSON");
  return [args] { return runCheck(*args); };
}

}  // namespace galm::apps
