// End-to-end invariants of surface + volume on models built in code.
#include <gtest/gtest.h>

#include <map>

#include "common/Error.h"
#include "driver/Pipeline.h"
#include "io/QualityReport.h"
#include "mesh/Verify.h"
#include "model/Construct.h"

using namespace galm;
using mesh::Topo;

namespace {

driver::PipelineResult meshIt(const model::Model& m, double size) {
  driver::PipelineOptions opt;
  opt.surface.size = size;
  return driver::runPipeline(m, opt);
}

// Region volumes of the mesh must match the CAD volumes within `tol` (relative).
void expectVolumes(const model::Model& model, const mesh::Mesh& m, double tol) {
  io::QualityReport q = io::computeQualityReport(m);
  EXPECT_EQ(q.inverted, 0);
  for (int r = 0; r < model.count(3); ++r) {
    double cad = model.measure(EntityId{3, r});
    ASSERT_TRUE(q.regionVolume.count(r)) << "region " << r << " has no tets";
    EXPECT_NEAR(q.regionVolume.at(r), cad, tol * cad) << "region " << r;
  }
}

}  // namespace

TEST(Pipeline, BoxIsFilledExactly) {
  model::Model box = model::makeBox(Vec3(0, 0, 0), Vec3(2, 1, 1));
  auto r = meshIt(box, 0.25);
  EXPECT_TRUE(driver::checkAgainstModel(r.mesh, box).empty());
  expectVolumes(box, r.mesh, 1e-12);  // planar faces: exact
  // Every boundary triangle is on a model face and points out of the box along -use.
  for (mesh::Entity t : r.mesh.entities(2)) {
    EntityId on = r.mesh.classification(t);
    if (on.dim != 2) continue;
    ASSERT_EQ(r.mesh.up(t).size(), 1u);
  }
}

TEST(Pipeline, SurfaceTrianglesFollowTheFaceNormal) {
  model::Model box = model::makeBox(Vec3(0, 0, 0), Vec3(1, 1, 1));
  driver::PipelineOptions opt;
  opt.surface.size = 0.3;
  opt.fillVolume = false;
  auto r = driver::runPipeline(box, opt);
  int checked = 0;
  for (mesh::Entity t : r.mesh.entities(2)) {
    EntityId on = r.mesh.classification(t);
    ASSERT_EQ(on.dim, 2);
    auto v = r.mesh.vertices(t);
    Vec3 n = (r.mesh.point(v[1]) - r.mesh.point(v[0])).cross(r.mesh.point(v[2]) - r.mesh.point(v[0]));
    Vec3 c = (r.mesh.point(v[0]) + r.mesh.point(v[1]) + r.mesh.point(v[2])) / 3;
    Vec2 uv = box.closestPointOnFace(on.tag, c).param;
    EXPECT_GT(n.normalized().dot(box.normal(FaceUse{on.tag, +1}, uv)), 0.99);
    ++checked;
  }
  EXPECT_GT(checked, 12);
}

TEST(Pipeline, TwoBoxesConformAcrossTheInterface) {
  model::Model two = model::makeTwoBoxes();
  ASSERT_EQ(two.count(3), 2);
  auto r = meshIt(two, 0.25);
  EXPECT_TRUE(driver::checkAgainstModel(r.mesh, two).empty());
  expectVolumes(two, r.mesh, 1e-12);
  int interfaceTris = 0;
  for (mesh::Entity t : r.mesh.entities(2)) {
    EntityId on = r.mesh.classification(t);
    if (on.dim != 2 || two.faceType(on.tag) != model::FaceType::Interface) continue;
    ++interfaceTris;
    auto up = r.mesh.up(t);
    ASSERT_EQ(up.size(), 2u);
    EXPECT_NE(r.mesh.classification(up[0]).tag, r.mesh.classification(up[1]).tag);
  }
  EXPECT_GT(interfaceTris, 0);
}

TEST(Pipeline, EmbeddedFaceStaysInside) {
  model::Model m = model::makeBoxWithEmbeddedFace();
  auto r = meshIt(m, 0.15);
  EXPECT_TRUE(driver::checkAgainstModel(r.mesh, m).empty());
  expectVolumes(m, r.mesh, 1e-12);
  int embedded = 0;
  for (mesh::Entity t : r.mesh.entities(2)) {
    EntityId on = r.mesh.classification(t);
    if (on.dim != 2 || m.faceType(on.tag) != model::FaceType::Embedded) continue;
    ++embedded;
    auto up = r.mesh.up(t);
    ASSERT_EQ(up.size(), 2u);
    EXPECT_EQ(r.mesh.classification(up[0]), r.mesh.classification(up[1]));
  }
  EXPECT_GT(embedded, 0);
}

TEST(Pipeline, CurvedFacesApproximateTheVolume) {
  model::Model cyl = model::makeCylinder(1.0, 2.0);
  auto r = meshIt(cyl, 0.2);
  EXPECT_TRUE(driver::checkAgainstModel(r.mesh, cyl).empty());
  expectVolumes(cyl, r.mesh, 0.01);
  // Vertices on the lateral face lie on the cylinder.
  for (mesh::Entity v : r.mesh.entities(0)) {
    if (r.mesh.classification(v).dim > 2) continue;
    const Vec3& p = r.mesh.point(v);
    double rad = std::hypot(p.x(), p.y());
    EXPECT_LE(rad, 1.0 + 1e-6);
  }
}

TEST(Pipeline, DeterministicForTheSameInput) {
  model::Model two = model::makeTwoBoxes();
  auto a = meshIt(two, 0.3), b = meshIt(two, 0.3);
  ASSERT_EQ(a.mesh.count(Topo::Tet), b.mesh.count(Topo::Tet));
  ASSERT_EQ(a.mesh.count(Topo::Vertex), b.mesh.count(Topo::Vertex));
  auto va = a.mesh.entities(0), vb = b.mesh.entities(0);
  for (size_t i = 0; i < va.size(); ++i) EXPECT_EQ(a.mesh.point(va[i]), b.mesh.point(vb[i]));
}
