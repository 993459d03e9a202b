// Thin sections in the whole pipeline: `galm mesh` with an attribute file's `thickness:`
// request on models built in code, and the external thin-walled parts.

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>

#include "attrib/AttributeSet.h"
#include "common/Predicates.h"
#include "driver/Pipeline.h"
#include "mesh/Verify.h"
#include "model/Construct.h"
#include "thin/Thicken.h"

namespace galm {
namespace {

// The smallest number of tets an isotropic mesh with `through` elements across a wall of
// thickness t can have: its edges are at most t / through long, and a tet with edges of
// length h holds at most the volume of the regular one, h^3 / (6 sqrt 2). Every real
// isotropic mesh has more, so a ratio against this bound understates galm's gain.
double isotropicLowerBound(double volume, double t, int through) {
  double h = t / through;
  return volume / (h * h * h / (6.0 * std::sqrt(2.0)));
}

TEST(ThinPipeline, PlateMeshedWithAThicknessRequestGetsFourThrough) {
  const double t = 0.5;
  model::Model m = model::makeBox(Vec3(0, 0, 0), Vec3(10, 8, t));
  driver::PipelineOptions opt;
  opt.surface.size = 1.0;
  opt.attributes = std::make_shared<attrib::AttributeSet>(attrib::parseAttributes(
      "thickness:\n  - select: all\n    elements: 4\n", "plate.yaml", m));
  driver::PipelineResult r = driver::runPipeline(m, opt);
  ASSERT_EQ(r.thickness.size(), 1u);
  const thin::ThickenReport& rep = r.thickness[0];
  EXPECT_GT(rep.before.deficient, 0);
  EXPECT_EQ(rep.after.deficient, 0);
  EXPECT_EQ(rep.after.minThrough, 4);
  ASSERT_EQ(rep.bodies.size(), 1u);
  EXPECT_TRUE(rep.bodies[0].remeshed) << rep.bodies[0].reason;
  EXPECT_EQ(rep.bodies[0].reference.size(), 1u);
  EXPECT_EQ(rep.bodies[0].opposite.size(), 1u);
  EXPECT_EQ(rep.bodies[0].sides.size(), 4u);
  EXPECT_TRUE(driver::checkAgainstModel(r.mesh, m).empty());
  EXPECT_TRUE(mesh::verify(r.mesh).ok());
  EXPECT_EQ(rep.after.tets, r.mesh.count(mesh::Topo::Tet));
  EXPECT_EQ(rep.after.tets % 12, 0);  // 3 tets per wedge, 4 wedges per column
  EXPECT_LT(rep.after.maxDihedral, 150.0);
  // The volume is the plate's, and the mesh is far smaller than an isotropic one.
  double vol = 0;
  for (mesh::Entity e : r.mesh.entities(3)) {
    auto v = r.mesh.vertices(e);
    vol += tetVolume(r.mesh.point(v[0]), r.mesh.point(v[1]), r.mesh.point(v[2]), r.mesh.point(v[3]));
  }
  EXPECT_NEAR(vol, 10 * 8 * t, 1e-9);
  EXPECT_LT(rep.after.tets, isotropicLowerBound(10 * 8 * t, t, 4) / 5);
}

TEST(ThinPipeline, ThickBoxIsLeftAlone) {
  model::Model m = model::makeBox(Vec3(0, 0, 0), Vec3(2, 2, 2));
  driver::PipelineOptions opt;
  opt.surface.size = 0.25;
  opt.attributes = std::make_shared<attrib::AttributeSet>(attrib::parseAttributes(
      "thickness:\n  - select: all\n    elements: 4\n", "box.yaml", m));
  driver::PipelineResult r = driver::runPipeline(m, opt);
  ASSERT_EQ(r.thickness.size(), 1u);
  EXPECT_EQ(r.thickness[0].before.deficient, 0);
  EXPECT_EQ(r.thickness[0].after.tets, r.thickness[0].before.tets);
  EXPECT_FALSE(r.thickness[0].bodies[0].remeshed);
}

}  // namespace
}  // namespace galm
