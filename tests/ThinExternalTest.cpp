// Thin sections on the third-party thin-walled parts (label "external"): each is meshed
// isotropically by the pipeline, then refined to 4 elements through its thickness.

#include <gtest/gtest.h>

#include <cmath>
#include <set>

#include "driver/Pipeline.h"
#include "common/Thresholds.h"
#include "mesh/Verify.h"
#include "model/Construct.h"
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

// The isotropic mesh a thickened part is compared with: galm mesh at size t / 4 on a
// 5 x 5 x t slab of the part's thickness t, measured in this run, scaled by the part's
// volume. (Even that mesh is still deficient in places: size t / 4 gives shortest paths of
// 2 or 3 edges where the tets cut across, so the real isotropic count is higher still.)
double isotropicTets(const ThinRun& run, double t, const char* name) {
  model::Model slab = model::makeBox(Vec3(0, 0, 0), Vec3(5, 5, t));
  driver::PipelineOptions iso;
  iso.surface.size = t / 4;
  const int slabTets = driver::runPipeline(slab, iso).mesh.count(mesh::Topo::Tet);
  const double isotropic = slabTets / (25.0 * t) * volumeOf(run.mesh.mesh);
  return isotropic;
}

TEST(ThinExternal, ShellSectorHasFourElementsThroughEverywhere) {
  ThinRun run = thicken("thin_shell_sector.stp");
  expectValid(run);
  const thin::ThickenReport& r = run.report;
  EXPECT_GT(r.before.deficient, 2000);
  EXPECT_EQ(r.after.deficient, 0);
  EXPECT_EQ(r.after.minThrough, 4);
  EXPECT_GE(r.after.fractionUnder170, 0.999);
  // The shell is wedge stacks only (no imprint, no refill): its largest dihedral is its
  // wall triangles' largest angle (see ThinPipelineTest's kWedgeBoundDeg), under 120
  // degrees for Frontal-Delaunay triangles on the smooth sector; the tilt of the side
  // diagonals is negligible (height t/4 = 0.25 mm under triangles of 1 mm).
  EXPECT_LT(r.after.maxDihedral, 120.0);
  EXPECT_LT(r.after.tets, isotropicTets(run, 1.0, "shell sector") / 5);
}

// The formed plate's two walls are split into CAD faces differently (fillet faces 0.01 to
// 0.03 mm wide on one wall only): the imprint gives the reference wall their topology, and
// the whole plate is rebuilt. The tets beside those sliver faces are flat (a few over 170
// deg after smoothing); everywhere else the plate is a stack of four wedges.
TEST(ThinExternal, FormedPlateHasFourElementsThroughEverywhere) {
  ThinRun run = thicken("thin_plate_part.step");
  expectValid(run);
  const thin::ThickenReport& r = run.report;
  EXPECT_GT(r.before.deficient, 50000);
  ASSERT_EQ(r.bodies.size(), 1u);
  EXPECT_TRUE(r.bodies[0].remeshed) << r.bodies[0].reason;
  EXPECT_EQ(r.after.deficient, 0);
  EXPECT_EQ(r.after.minThrough, 4);
  EXPECT_GE(r.after.fractionUnder170, 0.999);
  EXPECT_LT(r.after.p999Dihedral, kFillMaxDihedralDeg);  // all but 0.1%: the repair's bound
  // 13.2's smoothing takes most tets over 170 degrees away (65 -> 11 when measured).
  EXPECT_GT(r.quality.over170, 0);
  EXPECT_LT(r.quality.over170Left, r.quality.over170 / 3);
  // Beside the 0.01 mm fillet faces a wedge stands over a face 25 times narrower than its
  // height t/4: flat, 180 - atan(0.01 / 0.25) = 177.7 degrees as built; the smoothing must
  // take the worst of them at least a degree under that, past the flat bound by at most one.
  EXPECT_LT(r.after.maxDihedral, kFlatDihedralDeg + 1.0);
  EXPECT_LT(r.after.tets, isotropicTets(run, 1.0, "formed plate") / 5);
}

// Three solids share faces: the duct (walls 2 mm) stands on the hood with its end, a side
// strip, and the hood stands on the flange. The duct is rebuilt, its seams with the hood
// keep their vertices and the hood's tets under its end are filled again; no deficient path
// is left on a face of the duct alone. The hood and the flange are listed with reasons.
TEST(ThinExternal, ExhaustManifoldDuctIsRebuiltOnTheHood) {
  ThinRun run = thicken("exhaust_manifold.brep");
  expectValid(run);
  const thin::ThickenReport& r = run.report;
  EXPECT_GT(r.before.deficient, 1000);
  std::set<int> rebuilt;
  for (const thin::BodyRemesh& b : r.bodies)
    if (b.remeshed) {
      rebuilt.insert(b.region);
      EXPECT_GT(b.refilledTets, 0);  // the hood under the duct's end
    }
  ASSERT_EQ(rebuilt.size(), 1u);
  // Every path left starts on a face of a region that was not rebuilt.
  for (const thin::RemainingPath& p : r.remaining) {
    bool other = false;
    for (int side : {-1, +1})
      if (auto g = run.model.regionOf({p.face, side}); g && !rebuilt.count(*g)) other = true;
    EXPECT_TRUE(other) << "face " << p.face << " at " << p.point.transpose();
  }
  EXPECT_LT(r.after.deficient, r.before.deficient * 2 / 3);
  EXPECT_LT(r.after.p999Dihedral, kFillMaxDihedralDeg);  // all but 0.1%: the repair's bound
  EXPECT_LT(r.after.tets, isotropicTets(run, 2.0, "exhaust manifold") / 5);
}

}  // namespace
}  // namespace galm
