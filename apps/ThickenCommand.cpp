#include <filesystem>
#include <iostream>

#include "apps/Commands.h"
#include "common/AtomicFile.h"
#include "common/Error.h"
#include "common/Log.h"
#include "mesh/Verify.h"
#include "model/Model.h"
#include "surface/MshFile.h"
#include "thin/Thicken.h"

namespace galm::apps {

namespace {

struct ThickenArgs {
  std::string input;
  std::string model;
  std::string output;
  std::string report;
  // The defaults are the option struct's own (one source of truth).
  int through = thin::ThickenOptions{}.through;
  double wallRatio = thin::ThickenOptions{}.wallRatio;
  double swapAbove = thin::ThickenOptions{}.swapAboveDeg;
  bool scaleInvariant = thin::ThickenOptions{}.scaleInvariant;
  bool quiet = false;
};

// The mesh must be classified on this model (as galm mesh writes it): every entity on an
// existing model entity, and tets to refine.
void checkMatches(mesh::Mesh& mesh, const model::Model& model, const ThickenArgs& a) {
  if (mesh.countDim(3) == 0) throwInput(a.input + ": the mesh has no tets");
  for (int d = 0; d <= 3; ++d)
    for (mesh::Entity e : mesh.entities(d)) {
      EntityId on = mesh.classification(e);
      if (on.dim < 0 || on.dim > 3 || on.tag < 0 || on.tag >= model.count(on.dim))
        throwInput(a.input + ": classified on " + std::string("VEFR").substr(on.dim, 1) +
                   std::to_string(on.tag) + ", which model " + a.model +
                   " does not have: was it meshed from this model by galm mesh?");
    }
  // Every boundary vertex lies on its model entity (parameters are set again first where
  // the file has none).
  thin::repairParameters(mesh, model);
  const double tol = 1e-4 * model.boundingBox().diagonal();
  for (mesh::Entity v : mesh.entities(0)) {
    EntityId on = mesh.classification(v);
    const Vec3& x = mesh.point(v);
    Vec3 at = on.dim == 0   ? model.vertexPoint(on.tag)
              : on.dim == 1 ? model.edgePoint(on.tag, mesh.param(v).x())
              : on.dim == 2 ? model.facePoint(on.tag, mesh.param(v))
                            : x;
    if ((at - x).norm() > tol)
      throwInput(a.input + ": vertex " + std::to_string(v.index) + " is " +
                 std::to_string((at - x).norm()) + " away from " +
                 std::string("VEFR").substr(on.dim, 1) + std::to_string(on.tag) + " of model " +
                 a.model + ", which it is classified on: was the mesh made from this model?");
  }
}

int runThicken(const ThickenArgs& a) {
  Logger log(a.quiet ? nullptr : &std::cerr);
  StageTimer total(log, "total");
  StageTimer readTimer(log, "read");
  surface::MshContents contents = surface::readMsh(a.input);
  ThickenArgs args = a;
  if (args.model.empty()) {
    // The model the mesh records (galm mesh writes its path into the file).
    if (contents.modelPath.empty())
      throwInput(a.input + ": the file records no model (galm mesh records the one it meshed; older "
                 "files and other writers do not): pass --model CAD");
    if (!std::filesystem::exists(contents.modelPath))
      throwInput(a.input + ": it was made from " + contents.modelPath +
                 ", which is not there any more: pass --model CAD");
    args.model = contents.modelPath;
  }
  model::Model model = model::Model::load(args.model);
  for (const std::string& w : model.warnings()) log.warn(w);
  checkMatches(contents.mesh, model, args);
  if (!mesh::verify(contents.mesh).ok())
    throwInput(a.input + ": the mesh is not valid (galm check " + a.input + " tells why)");
  readTimer.done(std::to_string(contents.mesh.count(mesh::Topo::Tet)) + " tets, model " +
                 std::to_string(model.count(2)) + " faces");

  thin::ThickenOptions options;
  options.through = a.through;
  options.wallRatio = a.wallRatio;
  options.swapAboveDeg = a.swapAbove;
  options.scaleInvariant = a.scaleInvariant;
  StageTimer thickenTimer(log, "thicken");
  thin::ThickenReport report = thin::thicken(contents.mesh, model, options, log);
  thickenTimer.done(std::to_string(report.after.tets) + " tets");

  StageTimer writeTimer(log, "write");
  surface::writeMsh(contents.mesh, contents.names, a.output, {},
                    std::filesystem::absolute(args.model).lexically_normal().string());
  if (!a.report.empty()) writeTextAtomically(a.report, thin::toJson(report));
  writeTimer.done(a.output + (a.report.empty() ? "" : ", " + a.report));
  total.done(std::to_string(report.after.tets) + " tets");
  if (!a.quiet) std::cout << thin::toText(report) << std::flush;
  return 0;
}

}  // namespace

Command addThickenCommand(CLI::App& app) {
  auto args = std::make_shared<ThickenArgs>();
  CLI::App* sub = app.add_subcommand(
      "thicken", "Refine a tet mesh so that thin sections have N elements through the thickness");
  sub->add_option("mesh", args->input, "Tet mesh written by galm mesh (.msh)")->required();
  sub->add_option("--model", args->model,
                  "The model the mesh was made from (.step/.iges/.brep): its faces give the "
                  "thickness direction and hold the new boundary nodes (default: the model "
                  "that galm mesh recorded in the mesh file)");
  sub->add_option("--through", args->through, "Elements wanted through the thickness")
      ->check(CLI::Range(2, 64))
      ->capture_default_str();
  sub->add_option("-o,--output", args->output, "Refined mesh (.msh)")->required();
  sub->add_option("--report", args->report,
                  "Also write the report (JSON): deficient paths, counts and angles before and after");
  sub->add_option("--wall-ratio", args->wallRatio,
                  "Middle to wall element height along each path (1: equal heights; 2: nodes "
                  "clustered towards both walls)")
      ->check(CLI::Range(0.1, 100.0))
      ->capture_default_str();
  sub->add_option("--swap-above", args->swapAbove,
                  "Quality swaps (13.2) around tets whose largest dihedral angle exceeds this "
                  "many degrees (180 turns them off)")
      ->check(CLI::Range(90.0, 180.0))
      ->capture_default_str();
  sub->add_flag("--scale-invariant,!--no-scale-invariant", args->scaleInvariant,
                "TetGen refills beside rebuilt bodies on the cavity scaled to a canonical size and "
                "rounded there, as galm mesh does by default")
      ->capture_default_str();
  sub->add_flag("-q,--quiet", args->quiet, "No progress lines");
  return [args] { return runThicken(*args); };
}

}  // namespace galm::apps
