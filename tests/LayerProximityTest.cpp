// The proximity rule and the clearance of exposed faces, exactly, on stacks, curves and
// triangles built in code: stacks thinned from the top with the first height kept, wall
// distances by ray casting (a ray along a face is no wall), and faces closer than their
// clearance counted only when they face each other across the cavity.
#include <gtest/gtest.h>

#include <cmath>

#include "attrib/SpacingLaws.h"
#include "layers/GrowthCurve.h"
#include "layers/LayerCollisions.h"
#include "layers/LayerProximity.h"
#include "mesh/Mesh.h"

using namespace galm;
using layers::CheckedTriangle;

namespace {

attrib::LayerStack geometricStack() {  // first 0.01, ratio 1.2, 5 layers: total 0.074416
  attrib::LayerParams p;
  p.first = 0.01;
  p.ratio = 1.2;
  p.count = 5;
  return attrib::resolveLayers(p);
}

double sum(const std::vector<double>& v) {
  double s = 0;
  for (double x : v) s += x;
  return s;
}

}  // namespace

TEST(LayerProximity, LimitKeepsTheFirstHeightAndCountWhileTheyFit) {
  const attrib::LayerStack s = geometricStack();
  ASSERT_NEAR(s.total, 0.074416, 1e-9);
  EXPECT_EQ(layers::limitTotal(s, 1.0).total, s.total) << "a stack that fits is unchanged";
  const attrib::LayerStack t = layers::limitTotal(s, 0.06);
  EXPECT_EQ(t.count, 5);
  EXPECT_NEAR(t.first, 0.01, 1e-12);
  EXPECT_NEAR(t.total, 0.06, 1e-12);
  EXPECT_NEAR(sum(t.thickness), 0.06, 1e-12);
  EXPECT_GE(t.ratio, 1.0);
  for (int k = 1; k < 5; ++k) {
    EXPECT_GE(t.thickness[k], t.thickness[k - 1] - 1e-15) << "upper layers thinned, not below";
    EXPECT_LT(t.thickness[k], s.thickness[k]);
  }
}

TEST(LayerProximity, LimitDropsLayersThenKeepsOneThinLayer) {
  const attrib::LayerStack s = geometricStack();
  const attrib::LayerStack t = layers::limitTotal(s, 0.035);  // 3 layers of 0.01 fit
  EXPECT_EQ(t.count, 3);
  EXPECT_NEAR(t.first, 0.01, 1e-15);
  EXPECT_NEAR(t.total, 0.03, 1e-15);
  const attrib::LayerStack one = layers::limitTotal(s, 0.007);  // below the first height
  EXPECT_EQ(one.count, 1);
  EXPECT_NEAR(one.total, 0.007, 1e-15);
  EXPECT_EQ(layers::limitTotal(s, 0.004).count, 0) << "less than half the first: no layer";
}

TEST(LayerProximity, LimitTakesTheGapFractionAndTheFillGap) {
  // 0.45 of the gap; a fill gap of 0.25 mesh sizes, or a third of a narrower gap
  layers::ProximityOptions o;
  EXPECT_NEAR(layers::proximityLimit(1.0, 0.1, o), 0.45, 1e-15);
  EXPECT_NEAR(layers::proximityLimit(1.0, 1.0, o), 0.375, 1e-15);  // (1 - 0.25) / 2
  EXPECT_NEAR(layers::proximityLimit(1.0, 2.0, o), 1.0 / 3.0, 1e-15);  // (1 - 1/3) / 2
  // A gap a twentieth of the mesh size keeps layers (a third of it), not none.
  EXPECT_NEAR(layers::proximityLimit(0.1, 2.0, o), 0.1 / 3.0, 1e-15);
  o.minFillShare = 0;  // the mesh-size rule alone
  EXPECT_EQ(layers::proximityLimit(0.1, 2.0, o), 0.0);
  EXPECT_TRUE(std::isinf(layers::proximityLimit(INFINITY, 1.0, o)));
}

TEST(LayerProximity, ThinningACurveKeepsItsFirstNodeAndDirection) {
  const attrib::LayerStack s = geometricStack();
  const Vec3 base(1, 2, 3), dir = Vec3(1, 1, 0).normalized();
  layers::GrowthCurve c = layers::makeInteriorGrowthCurve(
      mesh::Entity{mesh::Topo::Vertex, 0}, base, EntityId{2, 4}, 0, dir, s, EntityId{3, 1});
  layers::thinGrowthCurve(c, 0.05);
  ASSERT_EQ(c.layerCount(), 5);
  EXPECT_NEAR((c.nodes[1] - base).norm(), 0.01, 1e-12);
  EXPECT_NEAR((c.nodes.back() - base).norm(), 0.05, 1e-12);
  EXPECT_NEAR((c.nodes.back() - base).normalized().dot(dir), 1.0, 1e-12);
  EXPECT_EQ(c.classification.front(), (EntityId{2, 4}));
  EXPECT_EQ(c.classification.back(), (EntityId{3, 1}));
  layers::thinGrowthCurve(c, 0.02);  // two layers of the first height
  EXPECT_EQ(c.layerCount(), 2);
  EXPECT_EQ(c.classification.size(), 3u);
}

// A wall triangle at z = 0 with vertex b, and one across the gap at z = 0.3.
TEST(LayerProximity, WallDistancesByRayCasting) {
  mesh::Mesh m;
  const EntityId face{2, 0}, other{2, 1};
  const mesh::Entity a = m.createVertex(Vec3(-1, -1, 0), face), b = m.createVertex(Vec3(0, 0, 0), face);
  const mesh::Entity c = m.createVertex(Vec3(1, -1, 0), face);
  const mesh::Entity d = m.createVertex(Vec3(-5, -5, 0.3), other), e = m.createVertex(Vec3(5, -5, 0.3), other);
  const mesh::Entity f = m.createVertex(Vec3(0, 5, 0.3), other);
  m.buildEntity(mesh::Topo::Triangle, face, std::array{a, c, b});
  m.buildEntity(mesh::Topo::Triangle, other, std::array{d, e, f});
  const std::vector<layers::WallRay> rays = {
      {b, Vec3(0, 0, 0), Vec3(0, 0, 1), 0.0},              // across the gap
      {b, Vec3(0, 0, 0), Vec3(0, 0, -1), 0.0},             // away from it
      {b, Vec3(0, 0, 0), Vec3(0, -1, 0), 0.0},             // along its own face
      {b, Vec3(0, 0, 0), Vec3(0, 1, 1).normalized(), 1e-6}};  // slanted, started off the wall
  const std::vector<double> d2 = layers::distancesToWalls(m, rays);
  EXPECT_NEAR(d2[0], 0.3, 1e-12);
  EXPECT_TRUE(std::isinf(d2[1]));
  EXPECT_TRUE(std::isinf(d2[2]));
  EXPECT_NEAR(d2[3], 0.3 * std::sqrt(2.0), 1e-9);
}

// A ray along a plane face of the wall is no hit, where the plane's triangles lie in it
// only up to round-off (a symmetry plane's nodes in other units): the ray would otherwise
// cross a triangle tilted by 1e-15, at a distance that is only the round-off's.
TEST(LayerProximity, ARayAlongItsPlaneUpToRoundOffHitsNothing) {
  mesh::Mesh m;
  const EntityId plane{2, 0};
  const mesh::Entity a = m.createVertex(Vec3(-1, -1, 0), plane), b = m.createVertex(Vec3(0, 0, 0), plane);
  const mesh::Entity c = m.createVertex(Vec3(-1, 1, 0), plane);
  const mesh::Entity p = m.createVertex(Vec3(2, -1, 1e-15), plane), q = m.createVertex(Vec3(2, 1, 1e-15), plane);
  const mesh::Entity r = m.createVertex(Vec3(3, 0, -1e-15), plane);
  m.buildEntity(mesh::Topo::Triangle, plane, std::array{a, b, c});
  m.buildEntity(mesh::Topo::Triangle, plane, std::array{p, r, q});
  const std::vector<layers::WallRay> rays = {{b, Vec3(0, 0, 0), Vec3(1, 0, 0), 1e-6}};
  EXPECT_TRUE(std::isinf(layers::distancesToWalls(m, rays)[0]));
}

namespace {

CheckedTriangle tri(double z, bool up, int64_t firstNode, double clearance) {
  CheckedTriangle t;
  t.points = {Vec3(0, 0, z), Vec3(1, 0, z), Vec3(0, 1, z)};
  if (!up) std::swap(t.points[1], t.points[2]);
  t.nodes = {firstNode, firstNode + 1, firstNode + 2};
  t.clearance = clearance;
  t.oriented = true;
  return t;
}

}  // namespace

TEST(LayerCollisions, FacesAcrossAThinGapCollideWithinTheirClearance) {
  // A layer top facing up at z = 0 and one facing down at z = 0.01: a gap of 0.01.
  EXPECT_EQ(layers::findIntersectingTriangles({tri(0, true, 0, 0.02), tri(0.01, false, 10, 0)})
                .size(),
            1u);
  EXPECT_TRUE(
      layers::findIntersectingTriangles({tri(0, true, 0, 0.005), tri(0.01, false, 10, 0.005)})
          .empty())
      << "wider than the clearance";
  EXPECT_TRUE(
      layers::findIntersectingTriangles({tri(0, true, 0, 0.02), tri(0.01, true, 10, 0.02)}).empty())
      << "the same way up: a step of one wall's layers, not a gap";
  EXPECT_TRUE(
      layers::findIntersectingTriangles({tri(0, false, 0, 0.02), tri(0.01, true, 10, 0.02)}).empty())
      << "back to back: each behind the other";
  EXPECT_TRUE(
      layers::findIntersectingTriangles({tri(0, true, 0, 0), tri(0.01, false, 10, 0)}).empty())
      << "no clearance: only intersections count";
}
