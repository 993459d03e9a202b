#include <iostream>

#include "apps/Commands.h"
#include "attrib/AttributeSet.h"
#include "attrib/Report.h"
#include "model/Model.h"

namespace galm::apps {

namespace {

struct AttribArgs {
  std::string model;
  std::string attributes;
  bool json = false;
};

// Shows what an attribute file will do before a long run: the file is read and validated
// against the model exactly as `galm mesh --attrib` does, so an error here is an error there.
int runAttrib(const AttribArgs& a) {
  model::Model model = model::Model::load(a.model);
  for (const std::string& w : model.warnings()) std::cerr << "galm: warning: " << w << "\n";
  attrib::AttributeSet set = attrib::loadAttributes(a.attributes, model);
  if (a.json) {
    std::cout << attrib::reportJson(set, model);
  } else {
    std::cout << attrib::reportText(set, model);
  }
  // Warnings also go to stderr, where the mesh command prints them.
  for (const std::string& w : set.warnings()) std::cerr << "galm: " << w << "\n";
  return 0;
}

}  // namespace

Command addAttribCommand(CLI::App& app) {
  auto args = std::make_shared<AttribArgs>();
  CLI::App* sub = app.add_subcommand(
      "attrib", "Validate an attribute file against a model and print what it resolves to");
  sub->add_option("model", args->model, "Model file (.step/.stp, .iges/.igs, .brep)")->required();
  sub->add_option("attributes", args->attributes, "Attribute file (YAML, see docs/attributes.md)")
      ->required();
  sub->add_flag("--json", args->json, "Print the resolved attributes as JSON");
  return [args] { return runAttrib(*args); };
}

}  // namespace galm::apps
