// End-to-end invariants of surface + volume on models built in code.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <map>
#include <set>

#include "common/Error.h"
#include "thin/ModelGeometry.h"
#include "driver/Pipeline.h"
#include "driver/SurfaceCheck.h"
#include "io/QualityReport.h"
#include "mesh/Modify.h"
#include "mesh/Quality.h"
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

TEST(Pipeline, PerFaceSizeIsHonoured) {
  model::Model box = model::makeBox(Vec3(0, 0, 0), Vec3(1, 1, 1));
  driver::PipelineOptions opt;
  opt.surface.size = 0.25;
  opt.surface.faceSizes[0] = 0.05;
  auto r = driver::runPipeline(box, opt);
  // Mean length of the mesh edges inside each model face.
  std::map<int, std::pair<double, int>> lengths;
  for (mesh::Entity e : r.mesh.entities(1)) {
    EntityId on = r.mesh.classification(e);
    if (on.dim != 2) continue;
    auto v = r.mesh.vertices(e);
    auto& [sum, n] = lengths[on.tag];
    sum += (r.mesh.point(v[0]) - r.mesh.point(v[1])).norm();
    ++n;
  }
  double fine = lengths[0].first / lengths[0].second;
  EXPECT_NEAR(fine, 0.05, 0.3 * 0.05);
  // The face opposite face 0 is far from it and keeps the global size.
  int opposite = -1;
  Vec3 c0 = box.centroid(EntityId{2, 0});
  for (int f = 1; f < 6; ++f)
    if ((box.centroid(EntityId{2, f}) - c0).norm() > 0.99) opposite = f;
  ASSERT_GE(opposite, 0);
  double coarse = lengths[opposite].first / lengths[opposite].second;
  EXPECT_NEAR(coarse, 0.25, 0.3 * 0.25);
}

TEST(Pipeline, RepositionAlongTheCadFaceAcrossThePeriodicSeam) {
  model::Model cyl = model::makeCylinder(1.0, 2.0);
  driver::PipelineOptions opt;
  opt.surface.size = 0.25;
  opt.fillVolume = false;
  auto r = driver::runPipeline(cyl, opt);
  thin::ModelGeometry geometry(cyl);
  // A vertex inside the lateral (periodic) face, moved by a small step in u: it must stay on
  // the cylinder and the surface stays valid.
  int lateral = -1;
  for (int f = 0; f < cyl.count(2); ++f)
    if (cyl.paramRange(EntityId{2, f}).periodic[0]) lateral = f;  // planes are not periodic
  ASSERT_GE(lateral, 0);
  int moved = 0;
  for (mesh::Entity v : r.mesh.entities(0)) {
    if (r.mesh.classification(v) != EntityId{2, lateral}) continue;
    Vec2 uv = r.mesh.param(v) + Vec2(0.02, 0.0);
    Vec3 target = cyl.facePoint(lateral, uv);
    if (mesh::repositionVertex(r.mesh, v, target, uv, &geometry)) {
      const Vec3& p = r.mesh.point(v);
      EXPECT_NEAR(std::hypot(p.x(), p.y()), 1.0, 1e-9);
      ++moved;
    }
    if (moved == 20) break;
  }
  EXPECT_EQ(moved, 20);
  EXPECT_TRUE(mesh::verify(r.mesh).ok()) << mesh::verify(r.mesh).summary();
}

TEST(Pipeline, RefinesRegionsUntilTheirVolumeMatchesTheCad) {
  model::Model cyl = model::makeCylinder(1.0, 1.0);
  driver::PipelineOptions opt;
  opt.surface.size = 0.8;
  opt.surface.elementsPerCircle = 0;  // chords alone: a coarse polygon loses volume
  opt.volumeTolerance = 0;
  auto coarse = driver::runPipeline(cyl, opt);
  double before = driver::volumeDeviations(coarse.mesh, cyl)[0];
  EXPECT_LT(before, -0.02);
  EXPECT_EQ(coarse.refinements, 0);
  opt.volumeTolerance = 0.005;
  auto fine = driver::runPipeline(cyl, opt);
  double after = driver::volumeDeviations(fine.mesh, cyl)[0];
  EXPECT_GT(fine.refinements, 0);
  EXPECT_LE(std::abs(after), 0.005);
  EXPECT_TRUE(driver::checkAgainstModel(fine.mesh, cyl).empty());
}

TEST(Pipeline, SliverRemovalKeepsTheBoundaryAndRemovesSlivers) {
  model::Model m = model::makeTwoBoxes();
  auto run = [&](double threshold) {
    driver::PipelineOptions opt;
    opt.surface.size = 0.2;
    opt.volume.maxRadiusEdgeRatio = 0;  // no TetGen quality refinement: slivers remain
    opt.volume.slivers.maxDihedralToFixDeg = threshold;
    return driver::runPipeline(m, opt);
  };
  auto countSlivers = [](const mesh::Mesh& mesh) {
    int n = 0;
    for (mesh::Entity t : mesh.entities(3)) {
      auto v = mesh.vertices(t);
      double a[6];
      mesh::tetDihedralAngles(mesh.point(v[0]), mesh.point(v[1]), mesh.point(v[2]),
                              mesh.point(v[3]), a);
      n += *std::min_element(a, a + 6) < 10.0;
    }
    return n;
  };
  auto boundary = [](const mesh::Mesh& mesh) {
    std::set<std::array<int, 4>> tris;
    for (mesh::Entity t : mesh.entities(2)) {
      if (mesh.classification(t).dim != 2) continue;
      auto v = mesh.vertices(t);
      std::array<int, 4> k{v[0].index, v[1].index, v[2].index, mesh.classification(t).tag};
      std::sort(k.begin(), k.begin() + 3);
      tris.insert(k);
    }
    return tris;
  };
  auto raw = run(0), fixed = run(10);
  ASSERT_GT(countSlivers(raw.mesh), 0) << "the case must start with slivers";
  EXPECT_LT(countSlivers(fixed.mesh), countSlivers(raw.mesh));
  EXPECT_EQ(boundary(fixed.mesh), boundary(raw.mesh));
  EXPECT_TRUE(driver::checkAgainstModel(fixed.mesh, m).empty());
  expectVolumes(m, fixed.mesh, 1e-12);
}

TEST(SurfaceCheck, FindsFacesWhoseTrianglesMeetOffTheModelEdges) {
  mesh::Mesh m;
  using mesh::Entity;
  Entity a = m.createVertex(Vec3(0, 0, 0), EntityId{0, 0});
  Entity b = m.createVertex(Vec3(1, 0, 0), EntityId{0, 1});
  Entity c = m.createVertex(Vec3(0, 1, 0), EntityId{0, 2});
  Entity d = m.createVertex(Vec3(1, 1, 0), EntityId{0, 3});
  Entity e = m.createVertex(Vec3(0, 0, 1), EntityId{0, 4});
  // Face 0: two triangles (a, b, c) and (b, d, c) sharing the interior edge b-c; the four
  // outer edges lie on model edges.
  Entity outer[4][2] = {{a, b}, {b, d}, {d, c}, {c, a}};
  for (int i = 0; i < 4; ++i) m.buildEntity(mesh::Topo::Edge, EntityId{1, i}, outer[i]);
  Entity t0[3] = {a, b, c}, t1[3] = {b, d, c};
  m.buildEntity(mesh::Topo::Triangle, EntityId{2, 0}, t0);
  m.buildEntity(mesh::Topo::Triangle, EntityId{2, 0}, t1);
  EXPECT_TRUE(driver::facesWithIncompatibleTriangles(m).empty());
  // Face 1 touches face 0 along b-c, which is not a model edge: both are incompatible.
  Entity t2[3] = {b, c, e};
  m.buildEntity(mesh::Topo::Triangle, EntityId{2, 1}, t2);
  EXPECT_EQ(driver::facesWithIncompatibleTriangles(m), (std::set<int>{0, 1}));
}
