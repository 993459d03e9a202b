// Thin walls inside thick regions grown as layers (driver/ThinWallLayers.h, issue 18): the
// stacks planned for N elements across, the layer stacks that keep their count when a gap
// limits them, and the pipeline on parts thin and thick in one solid.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>
#include <string>

#include "attrib/AttributeSet.h"
#include "common/Predicates.h"
#include "driver/Pipeline.h"
#include "driver/ThinWallLayers.h"
#include "layers/GrowthCurve.h"
#include "thin/OppositeVertices.h"
#include "mesh/Quality.h"
#include "mesh/Verify.h"
#include "model/Construct.h"

namespace galm {
namespace {

// Both walls grow floor(N / 2) layers and the fill keeps the middle element: 2L + 1 >= N;
// a wall alone grows N - 1 and the fill makes the N-th.
TEST(ThinWallStack, BothWallsShareTheElementsAroundTheFill) {
  for (int n = 2; n <= 9; ++n) {
    const driver::ThinWallStack both = driver::stackFor(n, true), one = driver::stackFor(n, false);
    EXPECT_EQ(both.layers, n / 2) << n;
    EXPECT_EQ(both.elements, 2 * both.layers + 1) << n;
    EXPECT_GE(both.elements, n) << n;
    EXPECT_LE(both.elements, n + 1) << n;
    EXPECT_EQ(one.layers, n - 1) << n;
    EXPECT_EQ(one.elements, n) << n;
    const driver::ThinWallStack spare = driver::stackFor(n, true, 1);
    EXPECT_EQ(spare.layers, both.layers + 1) << n;
    EXPECT_EQ(spare.elements, both.elements + 2) << n;
  }
}

// A thin wall's stack limited by its gap scales every layer alike: the count is the number
// of elements across, never dropped (a boundary-layer stack drops its upper layers).
TEST(ThinWallStack, AGapLimitScalesAThinWallStackAndKeepsItsCount) {
  attrib::LayerStack s;
  s.count = 3;
  s.first = 1.0;
  s.thickness = {1.0, 1.0, 1.0};
  s.total = 3.0;
  s.gapShare = 0.75;
  const attrib::LayerStack thin = layers::limitTotal(s, 0.6);
  ASSERT_EQ(thin.count, 3);
  for (double t : thin.thickness) EXPECT_NEAR(t, 0.2, 1e-15);
  EXPECT_NEAR(thin.total, 0.6, 1e-15);
  EXPECT_EQ(thin.gapShare, 0.75);
  s.gapShare = 0;  // the boundary-layer rule: layers go, one of them the whole limit
  const attrib::LayerStack bl = layers::limitTotal(s, 0.6);
  EXPECT_EQ(bl.count, 1);
  EXPECT_NEAR(bl.total, 0.6, 1e-15);
}

// Every reason a path is left after the thin-wall layers, from what the path runs on and
// where its vertex lies: each branch of thinWallReason, with the entity it must name.
TEST(ThinWallReason, NamesWhatTheLeftPathRunsOnOrWhereItsVertexLies) {
  thin::RemainingPath p;
  p.face = 7;
  p.vertexOn = EntityId{2, 7};
  p.pathOn = EntityId{3, 0};
  EXPECT_NE(driver::thinWallReason(p, false).find("grows no thin-wall layers"), std::string::npos);
  EXPECT_NE(driver::thinWallReason(p, true).find("lowered here"), std::string::npos);
  p.pathOn = EntityId{2, 3};  // along the end face 3
  EXPECT_NE(driver::thinWallReason(p, true).find("along face 3"), std::string::npos);
  p.pathOn = EntityId{1, 12};
  EXPECT_NE(driver::thinWallReason(p, true).find("along model edge 12"), std::string::npos);
  p.pathOn = EntityId{3, 0};
  p.vertexOn = EntityId{1, 5};
  EXPECT_NE(driver::thinWallReason(p, true).find("model edge 5"), std::string::npos);
  p.vertexOn = EntityId{0, 2};
  EXPECT_NE(driver::thinWallReason(p, true).find("model vertex 2"), std::string::npos);
  // After splits along the paths left: why they left this one too.
  thin::PathSplitStats splits;
  EXPECT_EQ(driver::thinWallReason(p, true, splits).find("split"), std::string::npos);  // none tried
  splits.rounds = 3;
  splits.splits = 20;
  const std::string refused = driver::thinWallReason(p, true, splits, 170.0);
  EXPECT_NE(refused.find("model vertex 2"), std::string::npos);
  EXPECT_NE(refused.find("could be split without a tet over 170 degrees"), std::string::npos);
  splits.rounds = 8;
  splits.exhausted = true;
  EXPECT_NE(driver::thinWallReason(p, true, splits).find("still short after 8 rounds"), std::string::npos);
}

driver::PipelineResult meshWithFourThrough(const model::Model& m, double size) {
  driver::PipelineOptions opt;
  opt.surface.size = size;
  opt.attributes = std::make_shared<attrib::AttributeSet>(attrib::parseAttributes(
      "thickness:\n  - select: all\n    elements: 4\n", "part.yaml", m));
  return driver::runPipeline(m, opt);
}

double meshVolume(const mesh::Mesh& m) {
  double v = 0;
  for (mesh::Entity t : m.entities(3)) {
    const auto p = m.vertices(t);
    v += tetVolume(m.point(p[0]), m.point(p[1]), m.point(p[2]), m.point(p[3]));
  }
  return v;
}

// The share of tets whose largest dihedral angle is under `deg`.
double shareUnder(const mesh::Mesh& m, double deg) {
  int under = 0, all = 0;
  for (mesh::Entity t : m.entities(3)) {
    const auto p = m.vertices(t);
    double a[6];
    mesh::tetDihedralAngles(m.point(p[0]), m.point(p[1]), m.point(p[2]), m.point(p[3]), a);
    under += *std::max_element(a, a + 6) < deg;
    ++all;
  }
  return all ? double(under) / all : 1.0;
}

// The share of the wall vertices with an opposite vertex whose shortest path has `through`
// edges or more, found by a search that walks up to 2N + 1 edges (the thesis' search stops
// at N + 1, so a vertex whose walk across takes longer, a path of more than N edges, drops
// out of its count; here it stays in).
std::pair<double, int> coveredShare(const mesh::Mesh& m, const model::Model& model, int through) {
  thin::OppositeOptions o;
  o.through = 2 * through;
  const thin::OppositeSearch s = thin::findOppositeVertices(m, model, o);
  int with = 0, ok = 0;
  for (const thin::OppositeVertex& v : s.vertices)
    if (v.opposite.valid()) ++with, ok += v.shortest >= through;
  return {with ? double(ok) / with : 1.0, with};
}

// A box casting (issue 18's done-when): walls and floor 0.3 thick with 1 to 2 edges across
// at size 0.25, thick bosses in the inner corners. The thin walls end at the bosses and
// the floor in the middle of faces, where no model edge closes them off: they grow
// thin-wall layers, 2 from each wall, and the fill keeps the middle. The bound on the
// tets: an isotropic mesh with 4 through the walls has edges of 0.3 / 4 everywhere, at
// least volume / (h^3 / (6 sqrt 2)) tets (regular tets of edge h fill at most the volume).
TEST(ThinWallLayers, ABossedBoxCastingGetsFourThroughItsWalls) {
  const double wall = 0.3;
  const model::Model m = model::makeBossedBox(6, 4, 2.5, wall, 0.8);
  ASSERT_EQ(m.count(3), 1);
  const driver::PipelineResult r = meshWithFourThrough(m, 0.25);
  ASSERT_EQ(r.thickness.size(), 1u);
  const thin::ThickenReport& rep = r.thickness[0];
  EXPECT_GT(r.thinWallUses, 0);
  EXPECT_GT(rep.before.deficient, rep.before.withOpposite / 2);  // the walls are thin
  const double covered = 1.0 - double(rep.after.deficient) / rep.after.withOpposite;
  EXPECT_GE(covered, 0.99) << rep.after.deficient << " of " << rep.after.withOpposite << " left";
  for (const thin::RemainingPath& p : rep.remaining) {
    EXPECT_FALSE(p.reason.empty());
  }
  EXPECT_TRUE(driver::checkAgainstModel(r.mesh, m).empty());
  EXPECT_TRUE(mesh::verify(r.mesh).ok());
  EXPECT_NEAR(meshVolume(r.mesh), m.measure({3, 0}), 1e-2 * m.measure({3, 0}));  // chords on the bosses
  EXPECT_GE(shareUnder(r.mesh, 170.0), 0.999);
  const auto [wide, with] = coveredShare(r.mesh, m, 4);
  EXPECT_GE(wide, 0.99) << "of " << with;
  const double h = wall / 4;
  const double isotropic = m.measure({3, 0}) / (h * h * h / (6 * std::sqrt(2.0)));
  EXPECT_LT(rep.after.tets, isotropic / 5);
}

// A thick block with a thin rib that ends flush with the block's ends (end sections): the
// rib 0.3 thick at size 0.4, one edge across. Its walls grow thin-wall layers; the ends
// are wide T-shaped faces, so they are no side strips, and their triangles would join the
// rib's two walls with one edge across its end section: they are meshed finer there, a
// triangle per element across. The bounds are issue 18's (99% with 4 through, 99.9% under
// 170 degrees), the face counts the model's (the two ends).
TEST(ThinWallLayers, ARibEndingOnTheBlocksEndsGetsFourThroughItsEndSections) {
  const double rib = 0.3;
  const model::Model m = model::makeRibbedBlock(6, 4, 2, rib, 1.5);
  ASSERT_EQ(m.count(3), 1);
  const driver::PipelineResult r = meshWithFourThrough(m, 0.4);
  ASSERT_EQ(r.thickness.size(), 1u);
  const thin::ThickenReport& rep = r.thickness[0];
  EXPECT_GE(r.thinWallUses, 2);      // the rib's two walls, and the block's faces near it
  EXPECT_EQ(r.thinWallEndFaces, 3);  // the block's two ends and the rib's top
  EXPECT_GT(rep.before.deficient, 0);
  EXPECT_TRUE(driver::checkAgainstModel(r.mesh, m).empty());
  EXPECT_TRUE(mesh::verify(r.mesh).ok());
  EXPECT_GE(shareUnder(r.mesh, 170.0), 0.999);
  const auto [wide, with] = coveredShare(r.mesh, m, 4);
  EXPECT_GE(wide, 0.99) << "of " << with;
  for (const thin::RemainingPath& p : rep.remaining) {
    EXPECT_FALSE(p.reason.empty());
  }
}

// A short ring at a coarse size (issue 18's item 2): 0.3 across its wall and 0.3 high, at
// size 0.3, one edge in both directions. The body rebuild stacks its wedges one way only,
// so the ring grows thin-wall layers from all four faces: every pair of opposite walls
// gets 4 through, both directions at once.
TEST(ThinWallLayers, AShortRingGetsFourThroughBothItsWallAndItsHeight) {
  const double wall = 0.3, height = 0.3;
  const model::Model m = model::makeRing(2.0, 2.0 + wall, height);
  const driver::PipelineResult r = meshWithFourThrough(m, 0.3);
  ASSERT_EQ(r.thickness.size(), 1u);
  const thin::ThickenReport& rep = r.thickness[0];
  EXPECT_EQ(r.thinWallUses, 4);  // inner and outer cylinders, top and bottom
  EXPECT_EQ(rep.before.minThrough, 1);
  const double covered = 1.0 - double(rep.after.deficient) / rep.after.withOpposite;
  EXPECT_GE(covered, 0.99) << rep.after.deficient << " of " << rep.after.withOpposite << " left";
  for (const thin::RemainingPath& p : rep.remaining) EXPECT_FALSE(p.reason.empty());
  EXPECT_TRUE(driver::checkAgainstModel(r.mesh, m).empty());
  EXPECT_TRUE(mesh::verify(r.mesh).ok());
  EXPECT_GE(shareUnder(r.mesh, 170.0), 0.999);
  const auto [wide, with] = coveredShare(r.mesh, m, 4);
  EXPECT_GE(wide, 0.99) << "of " << with;
}

}  // namespace
}  // namespace galm
