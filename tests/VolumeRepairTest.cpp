// Repairs of the volume fill on 1-3 elements built in code: a cap tet (dihedral angles
// near 180 degrees) removed by face removal, a flat boundary triangle swapped and one
// split onto its model edge, and a fixed (boundary layer) tet left alone.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

#include "common/Predicates.h"
#include "mesh/Mesh.h"
#include "mesh/Quality.h"
#include "mesh/Verify.h"
#include "MeshTestUtil.h"
#include "volume/FlatTriangles.h"
#include "volume/SliverRemoval.h"

using namespace galm;
using mesh::Entity;
using mesh::Topo;
using mesh::test::maxDihedral;

namespace {

void addTet(mesh::Mesh& m, Entity a, Entity b, Entity c, Entity d) {
  std::array<Entity, 4> v{a, b, c, d};
  if (orient3d(m.point(a), m.point(b), m.point(c), m.point(d)) < 0) std::swap(v[1], v[2]);
  m.buildEntity(Topo::Tet, EntityId{3, 0}, v);
}

// Triangle abc, a cap tet abcp with p just above its centre, and a tet abcq below: the
// boundary is the six outer triangles on model face 0, abc is interior.
struct Cap {
  mesh::Mesh m;
  Entity a, b, c, p, q;
  Cap() {
    const EntityId face{2, 0}, region{3, 0};
    a = m.createVertex(Vec3(0, 0, 0), face);
    b = m.createVertex(Vec3(1, 0, 0), face);
    c = m.createVertex(Vec3(0.5, 0.9, 0), face);
    p = m.createVertex(Vec3(0.5, 0.3, 0.005), face);
    q = m.createVertex(Vec3(0.5, 0.3, -0.8), face);
    for (auto [x, y, z] : {std::array{a, b, p}, {b, c, p}, {c, a, p}, {a, b, q}, {b, c, q},
                           {c, a, q}}) {
      std::array<Entity, 3> t{x, y, z};
      m.buildEntity(Topo::Triangle, face, t);
    }
    std::array<Entity, 3> mid{a, b, c};
    m.buildEntity(Topo::Triangle, region, mid);
    addTet(m, a, b, c, p);
    addTet(m, a, b, c, q);
  }
};

}  // namespace

TEST(SliverRemoval, FaceRemovalTakesOutACap) {
  Cap cap;
  ASSERT_GT(maxDihedral(cap.m), 175.0) << "the case must start with a cap";
  volume::SliverStats s = volume::removeSlivers(cap.m);
  EXPECT_EQ(s.slivers, 1);
  EXPECT_EQ(s.swaps, 1);
  EXPECT_EQ(s.left, 0);
  EXPECT_EQ(cap.m.count(Topo::Tet), 3);
  EXPECT_TRUE(cap.m.findEdge(cap.p, cap.q).valid());
  EXPECT_LT(maxDihedral(cap.m), 170.0);
  EXPECT_EQ(cap.m.count(Topo::Triangle), 6 + 3);  // the outer six kept, three new inside
  mesh::VerifyReport r = mesh::verify(cap.m);
  EXPECT_TRUE(r.ok()) << r.summary();
}

TEST(SliverRemoval, FixedTetsStay) {
  Cap cap;
  volume::SliverOptions o;
  o.isFixed = [](Entity) { return true; };
  volume::SliverStats s = volume::removeSlivers(cap.m, o);
  EXPECT_EQ(s.slivers, 0);
  EXPECT_EQ(cap.m.count(Topo::Tet), 2);
}

TEST(SliverRemoval, DihedralQualityPenalisesFoldsMoreThanFlatAngles) {
  const Vec3 a(0, 0, 0), b(1, 0, 0), c(0, 1, 0), d(0, 0, 1);
  EXPECT_GT(volume::tetDihedralQuality(a, b, c, d), 0.5);
  EXPECT_LT(volume::tetDihedralQuality(a, c, b, d), 0.0);  // inverted
  Cap cap;  // the cap's folds near 180 degrees
  auto v = cap.m.vertices(cap.m.entities(3)[0]);
  const double capQ = volume::tetDihedralQuality(cap.m.point(v[0]), cap.m.point(v[1]),
                                                 cap.m.point(v[2]), cap.m.point(v[3]));
  EXPECT_GT(capQ, 0.0);
  EXPECT_LT(capQ, 0.05);
}

// With a bound `above`, the quality is the full one wherever it is above the bound (to the
// bit), at most the bound (0) wherever it is not, and negative exactly for inverted tets:
// on random tets, slivers and caps among them, against bounds just below, at and above
// each tet's own quality.
TEST(SliverRemoval, DihedralQualityWithABoundIsExactAboveItAndAtMostItBelow) {
  std::mt19937_64 random(3);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  int inverted = 0, stopped = 0;
  for (int i = 0; i < 5000; ++i) {
    const Vec3 a(u(random), u(random), u(random)), b(u(random), u(random), u(random)),
        c(u(random), u(random), u(random));
    // A fifth of the tets nearly flat: d just off plane abc.
    const Vec3 n = (b - a).cross(c - a).normalized();
    const Vec3 d = i % 5 == 0 ? (a + b + c) / 3.0 + 1e-3 * u(random) * n : Vec3(u(random), u(random), u(random));
    for (const double weight : {volume::kObtuseWeight, 0.125}) {
      const double full = volume::tetDihedralQuality(a, b, c, d, weight);
      if (full < 0) ++inverted;
      for (const double above : {std::nextafter(full, -1.0), full, std::nextafter(full, 2.0), 0.05, 0.3, 0.9}) {
        const double q = volume::tetDihedralQuality(a, b, c, d, weight, above);
        EXPECT_EQ(q < 0, full < 0) << "tet " << i;
        if (full > above) {
          EXPECT_EQ(q, full) << "tet " << i << " above " << above;
        } else {
          EXPECT_LE(q, above) << "tet " << i << " above " << above;
          stopped += q != full;
        }
      }
    }
  }
  // Both sides of the bound and inverted tets are exercised.
  EXPECT_GT(inverted, 1000);
  EXPECT_GT(stopped, 1000);
}

// Quad a-d-b-c on model face 0 split by its diagonal ab into a flat triangle (c almost on
// ab) and a good one: the repair swaps ab for cd.
TEST(FlatTriangles, LongEdgeInsideAFaceIsSwapped) {
  mesh::Mesh m;
  const EntityId face{2, 0}, edge{1, 0};
  Entity a = m.createVertex(Vec3(0, 0, 0), edge), b = m.createVertex(Vec3(2, 0, 0), edge);
  Entity c = m.createVertex(Vec3(1, 0.01, 0), edge), d = m.createVertex(Vec3(1, -1, 0), edge);
  for (auto [x, y] : {std::array{a, c}, {c, b}, {b, d}, {d, a}}) {
    std::array<Entity, 2> e{x, y};
    m.buildEntity(Topo::Edge, edge, e);
  }
  std::array<Entity, 3> t1{a, b, c}, t2{b, a, d};
  std::vector<Entity> tris{m.buildEntity(Topo::Triangle, face, t1),
                           m.buildEntity(Topo::Triangle, face, t2)};
  ASSERT_GT(volume::maxTriangleAngleDeg(m.point(a), m.point(b), m.point(c)), 178.0);
  volume::FlatTriangleStats s = volume::repairFlatTriangles(m, tris, {});
  EXPECT_EQ(s.flat, 1);
  EXPECT_EQ(s.swaps, 1);
  EXPECT_EQ(s.splits, 0);
  EXPECT_EQ(s.left, 0);
  EXPECT_FALSE(m.findEdge(a, b).valid());
  EXPECT_TRUE(m.findEdge(c, d).valid());
  ASSERT_EQ(tris.size(), 2u);
  for (Entity t : tris) {
    auto v = m.vertices(t);
    EXPECT_LT(volume::maxTriangleAngleDeg(m.point(v[0]), m.point(v[1]), m.point(v[2])), 100.0);
    EXPECT_GT(mesh::triangleNormal(m.point(v[0]), m.point(v[1]), m.point(v[2])).z(), 0.0)
        << "the swap keeps the face's orientation";
  }
}

// A flat triangle whose long edge lies on model edge 0 cannot be swapped: it is split at
// the foot of the flat corner, the new vertex put on the edge by the closest-point query.
TEST(FlatTriangles, LongEdgeOnAModelEdgeIsSplitOntoTheEdge) {
  mesh::Mesh m;
  const EntityId face{2, 0}, edge{1, 0}, other{1, 1};
  Entity a = m.createVertex(Vec3(0, 0, 0), EntityId{0, 0});
  Entity b = m.createVertex(Vec3(2, 0, 0), EntityId{0, 1});
  Entity c = m.createVertex(Vec3(0.6, 0.01, 0), other);
  std::array<Entity, 2> ab{a, b}, bc{b, c}, ca{c, a};
  m.buildEntity(Topo::Edge, edge, ab);
  m.buildEntity(Topo::Edge, other, bc);
  m.buildEntity(Topo::Edge, other, ca);
  std::array<Entity, 3> t{a, b, c};
  std::vector<Entity> tris{m.buildEntity(Topo::Triangle, face, t)};
  volume::FlatTriangleOptions o;
  int queries = 0;
  o.closestPoint = [&](EntityId on, const Vec3& x, Vec3& point, Vec2& param) {
    EXPECT_EQ(on, edge);
    ++queries;
    point = Vec3(x.x(), 0, 0);  // model edge 0 is the x axis
    param = Vec2(x.x(), 0);
    return true;
  };
  volume::FlatTriangleStats s = volume::repairFlatTriangles(m, tris, o);
  EXPECT_EQ(s.flat, 1);
  EXPECT_EQ(s.swaps, 0);
  EXPECT_EQ(s.splits, 1);
  EXPECT_EQ(s.left, 0);
  EXPECT_EQ(queries, 1);
  ASSERT_EQ(tris.size(), 2u);
  EXPECT_EQ(m.count(Topo::Vertex), 4);
  for (Entity v : m.entities(0))
    if (v != a && v != b && v != c) {
      EXPECT_EQ(m.classification(v), edge);
      EXPECT_NEAR(m.point(v).x(), 0.6, 1e-12);
      EXPECT_NEAR(m.param(v).x(), 0.6, 1e-12);
    }
  for (Entity tri : tris) {
    auto v = m.vertices(tri);
    EXPECT_LT(volume::maxTriangleAngleDeg(m.point(v[0]), m.point(v[1]), m.point(v[2])), 100.0);
  }
  // Without the geometry the edge stays as it is.
  mesh::Mesh m2;
  Entity a2 = m2.createVertex(Vec3(0, 0, 0), EntityId{0, 0});
  Entity b2 = m2.createVertex(Vec3(2, 0, 0), EntityId{0, 1});
  Entity c2 = m2.createVertex(Vec3(0.6, 0.01, 0), other);
  std::array<Entity, 2> ab2{a2, b2};
  m2.buildEntity(Topo::Edge, edge, ab2);
  std::array<Entity, 3> t2{a2, b2, c2};
  std::vector<Entity> tris2{m2.buildEntity(Topo::Triangle, face, t2)};
  EXPECT_EQ(volume::repairFlatTriangles(m2, tris2, {}).left, 1);
}
