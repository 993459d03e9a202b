// Thin sections on the third-party thin-walled parts (label "external"): each is meshed
// isotropically by the pipeline, then refined to 4 elements through its thickness.

#include <gtest/gtest.h>

#include <cmath>

#include "driver/Pipeline.h"
#include "mesh/Verify.h"
#include "thin/Thicken.h"

namespace galm {
namespace {

struct ThinRun {
  model::Model model;
  driver::PipelineResult mesh;
  thin::ThickenReport report;
};

ThinRun thicken(const std::string& file) {
  model::Model m = model::Model::load(std::string(GALM_EXTERNAL_DIR) + "/" + file);
  driver::PipelineOptions opt;
  driver::PipelineResult r = driver::runPipeline(m, opt);
  thin::ThickenOptions o;
  o.through = 4;
  thin::ThickenReport rep = thin::thicken(r.mesh, m, o);
  std::printf("%s: %s", file.c_str(), thin::toText(rep).c_str());
  return ThinRun{std::move(m), std::move(r), std::move(rep)};
}

// The result is always a valid mesh of the model, and every deficient path left is listed
// with a reason.
void expectValid(const ThinRun& run) {
  EXPECT_TRUE(mesh::verify(run.mesh.mesh).ok());
  auto problems = driver::checkAgainstModel(run.mesh.mesh, run.model);
  EXPECT_TRUE(problems.empty()) << (problems.empty() ? "" : problems[0]);
  EXPECT_EQ(int(run.report.remaining.size()), run.report.after.deficient);
  for (const thin::RemainingPath& p : run.report.remaining) EXPECT_FALSE(p.reason.empty());
}

double volumeOf(const mesh::Mesh& m) {
  double v = 0;
  for (mesh::Entity t : m.entities(3)) {
    auto x = m.vertices(t);
    Vec3 a = m.point(x[0]), b = m.point(x[1]), c = m.point(x[2]), d = m.point(x[3]);
    v += (b - a).cross(c - a).dot(d - a) / 6.0;
  }
  return v;
}

TEST(ThinExternal, ShellSectorHasFourElementsThroughEverywhere) {
  ThinRun run = thicken("thin_shell_sector.stp");
  expectValid(run);
  const thin::ThickenReport& r = run.report;
  EXPECT_GT(r.before.deficient, 2000);
  EXPECT_EQ(r.after.deficient, 0);
  EXPECT_EQ(r.after.minThrough, 4);
  EXPECT_GE(r.after.fractionUnder170, 0.999);
  EXPECT_LT(r.after.maxDihedral, 120.0);
  // An isotropic mesh with 4 elements through 1 mm has edges <= 0.25 mm, so at least
  // V / (0.25^3 / (6 sqrt 2)) tets; galm's must be under a fifth of that.
  const double t = 1.0, h = t / 4;
  const double isotropic = volumeOf(run.mesh.mesh) / (h * h * h / (6.0 * std::sqrt(2.0)));
  std::printf("shell sector: %d tets, isotropic with 4 through >= %.0f (ratio %.4f)\n",
              r.after.tets, isotropic, r.after.tets / isotropic);
  EXPECT_LT(r.after.tets, isotropic / 5);
}

TEST(ThinExternal, FormedPlateStaysValidAndListsWhatIsLeft) {
  ThinRun run = thicken("thin_plate_part.step");
  expectValid(run);
  EXPECT_GT(run.report.before.deficient, 50000);
  EXPECT_LE(run.report.after.deficient, run.report.before.deficient);
  EXPECT_LE(run.report.after.p999Dihedral, std::max(170.0, run.report.before.p999Dihedral));
}

TEST(ThinExternal, ExhaustManifoldStaysValidAndListsWhatIsLeft) {
  ThinRun run = thicken("exhaust_manifold.brep");
  expectValid(run);
  EXPECT_GT(run.report.before.deficient, 1000);
  EXPECT_LE(run.report.after.deficient, run.report.before.deficient);
  EXPECT_LE(run.report.after.p999Dihedral, std::max(170.0, run.report.before.p999Dihedral));
}

}  // namespace
}  // namespace galm
