// Vertex improvement of the volume fill on meshes built in code: a fold against a kept
// crease of the boundary that only an inserted vertex removes, a badly placed interior
// vertex smoothed back into its star, and fixed (boundary layer) tets left alone.
#include <gtest/gtest.h>

#include <algorithm>

#include "common/Predicates.h"
#include "mesh/Mesh.h"
#include "mesh/Quality.h"
#include "mesh/Verify.h"
#include "MeshTestUtil.h"
#include "volume/SliverRemoval.h"
#include "volume/VertexImprovement.h"

using namespace galm;
using mesh::Entity;
using mesh::Topo;
using mesh::test::maxDihedral;

namespace {

double meshVolume(const mesh::Mesh& m) {
  double sum = 0;
  for (Entity t : m.entities(3)) {
    auto v = m.vertices(t);
    const Vec3 &a = m.point(v[0]), &b = m.point(v[1]), &c = m.point(v[2]), &d = m.point(v[3]);
    EXPECT_GT(orient3d(a, b, c, d), 0.0) << "every tet positively oriented";
    sum += (b - a).dot((c - a).cross(d - a)) / 6.0;
  }
  return sum;
}

void addTet(mesh::Mesh& m, Entity a, Entity b, Entity c, Entity d) {
  std::array<Entity, 4> v{a, b, c, d};
  if (orient3d(m.point(a), m.point(b), m.point(c), m.point(d)) < 0) std::swap(v[1], v[2]);
  m.buildEntity(Topo::Tet, EntityId{3, 0}, v);
}

void addBoundary(mesh::Mesh& m, std::initializer_list<std::array<Entity, 3>> tris) {
  for (const auto& t : tris) m.buildEntity(Topo::Triangle, EntityId{2, 0}, t);
}

// The hull of a, b, c, d, e with its bottom a crease: triangles abc (z = 0) and abd (d
// lifted by h) meet at ab at 180 - atan(2h) degrees inside. It is meshed by the three tets
// around the interior edge cd; one of them, abcd, leans on both bottom triangles and has
// that angle at ab. (Here the 3-2 removal of cd would also remove it; the tests run
// vertex improvement alone.)
struct Crease {
  mesh::Mesh m;
  Entity a, b, c, d, e;
  explicit Crease(double h) {
    const EntityId face{2, 0};
    a = m.createVertex(Vec3(0, 0, 0), face);
    b = m.createVertex(Vec3(1, 0, 0), face);
    c = m.createVertex(Vec3(0.5, 1, 0), face);
    d = m.createVertex(Vec3(0.5, -1, h), face);
    e = m.createVertex(Vec3(0.5, 0, 1), face);
    addBoundary(m, {{a, b, c}, {a, b, d}, {a, c, e}, {b, c, e}, {a, d, e}, {b, d, e}});
    addTet(m, a, b, c, d);
    addTet(m, c, d, e, a);
    addTet(m, c, d, e, b);
  }
};

}  // namespace

TEST(VertexImprovement, InsertedVertexSplitsAFoldAtAKeptCrease) {
  Crease x(0.02);
  ASSERT_GT(maxDihedral(x.m), 177.0) << "the case must start with a fold";
  const double before = meshVolume(x.m);
  volume::VertexImprovementStats s = volume::improveByVertices(x.m);
  EXPECT_EQ(s.bad, 1);
  EXPECT_EQ(s.moved, 0) << "no interior vertex to move";
  EXPECT_EQ(s.inserted, 1);
  EXPECT_EQ(s.left, 0);
  EXPECT_LT(maxDihedral(x.m), 170.0);
  EXPECT_NEAR(meshVolume(x.m), before, 1e-12);
  // The six boundary triangles are still there, and the new vertex is interior.
  for (auto t : {std::array{x.a, x.b, x.c}, {x.a, x.b, x.d}, {x.a, x.c, x.e}, {x.b, x.c, x.e},
                 {x.a, x.d, x.e}, {x.b, x.d, x.e}})
    EXPECT_TRUE(x.m.findEntity(Topo::Triangle, t).valid());
  EXPECT_EQ(x.m.count(Topo::Vertex), 6);
  for (Entity v : x.m.entities(0)) {
    if (v != x.a && v != x.b && v != x.c && v != x.d && v != x.e) {
      EXPECT_EQ(x.m.classification(v).dim, 3);
    }
  }
  mesh::VerifyReport r = mesh::verify(x.m);
  EXPECT_TRUE(r.ok()) << r.summary();
}

TEST(VertexImprovement, FixedTetsStay) {
  Crease x(0.02);
  volume::VertexImprovementOptions o;
  o.isFixed = [](Entity) { return true; };
  volume::VertexImprovementStats s = volume::improveByVertices(x.m, o);
  EXPECT_EQ(s.bad, 0);
  EXPECT_EQ(x.m.count(Topo::Tet), 3);
  EXPECT_EQ(x.m.count(Topo::Vertex), 5);
}

TEST(VertexImprovement, FoldsAgainstAFixedTetAreCountedAsLeft) {
  // Only the folded tet may change, and every cavity around it would take a fixed one.
  Crease x(0.02);
  const Entity fold = x.m.entities(3)[0];
  volume::VertexImprovementOptions o;
  o.isFixed = [fold](Entity t) { return t != fold; };
  volume::VertexImprovementStats s = volume::improveByVertices(x.m, o);
  EXPECT_EQ(s.bad, 1);
  EXPECT_EQ(s.inserted, 0);
  EXPECT_EQ(s.left, 1);
  EXPECT_EQ(x.m.count(Topo::Tet), 3);
}

// A regular tet a, b, c, d split into four around interior vertex v, which sits just
// above face abc: the tet on abc is a cap. Smoothing moves v back into the middle.
TEST(VertexImprovement, BadlyPlacedInteriorVertexIsSmoothed) {
  mesh::Mesh m;
  const EntityId face{2, 0};
  Entity a = m.createVertex(Vec3(0, 0, 0), face), b = m.createVertex(Vec3(1, 0, 0), face);
  Entity c = m.createVertex(Vec3(0.5, 0.866, 0), face);
  Entity d = m.createVertex(Vec3(0.5, 0.289, 0.816), face);
  Entity v = m.createVertex(Vec3(0.5, 0.289, 0.004), EntityId{3, 0});
  addBoundary(m, {{a, b, c}, {a, b, d}, {b, c, d}, {c, a, d}});
  addTet(m, a, b, c, v);
  addTet(m, a, b, d, v);
  addTet(m, b, c, d, v);
  addTet(m, c, a, d, v);
  ASSERT_GT(maxDihedral(m), 175.0);
  const double before = meshVolume(m);
  volume::VertexImprovementStats s = volume::improveByVertices(m);
  EXPECT_GE(s.bad, 1);
  EXPECT_GE(s.moved, 1);
  EXPECT_EQ(s.left, 0);
  EXPECT_LT(maxDihedral(m), 140.0);
  EXPECT_NEAR(meshVolume(m), before, 1e-12);
  EXPECT_GT(m.point(v).z(), 0.1) << "v moved off face abc";
  mesh::VerifyReport r = mesh::verify(m);
  EXPECT_TRUE(r.ok()) << r.summary();
}

TEST(VertexImprovement, FoldQualityIsLowForFoldsAndSmallAngles) {
  const Vec3 a(0, 0, 0), b(1, 0, 0), c(0, 1, 0), d(0, 0, 1);
  EXPECT_GT(volume::foldQuality(a, b, c, d), 0.1);
  EXPECT_LT(volume::foldQuality(a, c, b, d), 0.0);  // inverted
  // A cap (fold near 180) is worse than a needle with a 2 degree angle.
  const Vec3 cap(0.3, 0.3, 0.005);
  const double fold = volume::foldQuality(a, b, c, cap);
  EXPECT_GT(fold, 0.0);
  EXPECT_LT(fold, 0.01);
}
