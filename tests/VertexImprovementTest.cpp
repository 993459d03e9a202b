// Vertex improvement of the volume fill on meshes built in code: a fold against a kept
// crease of the boundary that only an inserted vertex removes, a badly placed interior
// vertex smoothed back into its star, fixed (boundary layer) tets left alone, and a cap
// over a kept triangle split under its apex (with the tet across, and undone if that fails).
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

namespace {

// A cap over a triangle of an interface: abc on model face 1 (z = 0) between region 0
// above and region 1 below. Above, the tet abce (its other faces on model face 0) is the
// star of a layer node d a hair over the foot (0.3, 0.3): the cap abcd and three layer
// tets (fixed) on d's other faces. So d cannot move, and a vertex inserted in the cap can
// only cap again. Below: the tets given.
struct CapOverInterface {
  mesh::Mesh m;
  Entity a, b, c, d, e;
  std::vector<Entity> layer;
  explicit CapOverInterface(double h) {
    const EntityId top{2, 0}, interface{2, 1};
    // The triangle's corners and sides are the model's vertices and edges, where the
    // interface meets the faces above and below.
    a = m.createVertex(Vec3(0, 0, 0), EntityId{0, 0});
    b = m.createVertex(Vec3(1, 0, 0), EntityId{0, 1});
    c = m.createVertex(Vec3(0, 1, 0), EntityId{0, 2});
    e = m.createVertex(Vec3(0.3, 0.3, 0.8), top);
    d = m.createVertex(Vec3(0.3, 0.3, h), EntityId{3, 0});
    m.buildEntity(Topo::Edge, EntityId{1, 0}, std::array{a, b});
    m.buildEntity(Topo::Edge, EntityId{1, 1}, std::array{b, c});
    m.buildEntity(Topo::Edge, EntityId{1, 2}, std::array{c, a});
    m.buildEntity(Topo::Triangle, interface, std::array{a, b, c});
    for (const auto& t : {std::array{a, b, e}, {b, c, e}, {c, a, e}}) m.buildEntity(Topo::Triangle, top, t);
    addTetIn(a, b, c, d, 0);
    for (const auto& [p, q] : {std::pair{a, b}, {b, c}, {c, a}}) layer.push_back(addTetIn(p, q, d, e, 0));
  }
  Entity addTetIn(Entity p, Entity q, Entity r, Entity s, int region) {
    std::array<Entity, 4> v{p, q, r, s};
    if (orient3d(m.point(p), m.point(q), m.point(r), m.point(s)) < 0) std::swap(v[1], v[2]);
    return m.buildEntity(Topo::Tet, EntityId{3, region}, v);
  }
  // The outer faces below, on model face 2.
  void addBelow(std::initializer_list<std::array<Entity, 3>> tris) {
    for (const auto& t : tris) m.buildEntity(Topo::Triangle, EntityId{2, 2}, t);
  }
  // The CAD plane of the interface, and the layer's tet fixed.
  volume::VertexImprovementOptions options() const {
    volume::VertexImprovementOptions o;
    o.isFixed = [l = layer](Entity t) { return std::find(l.begin(), l.end(), t) != l.end(); };
    o.closestPoint = [](EntityId on, const Vec3& y, Vec3& point, Vec2& param) {
      EXPECT_EQ(on, (EntityId{2, 1})) << "only the interface is split";
      point = Vec3(y.x(), y.y(), 0);
      param = Vec2(y.x(), y.y());
      return true;
    };
    return o;
  }
  // The vertices on the interface other than a, b, c.
  std::vector<Entity> splitPoints() const {
    std::vector<Entity> out;
    for (Entity v : m.entities(0))
      if (m.classification(v) == EntityId{2, 1} && v != a && v != b && v != c) out.push_back(v);
    return out;
  }
  int interfaceTriangles() const {
    int n = 0;
    for (Entity f : m.entities(2)) n += m.classification(f) == EntityId{2, 1};
    return n;
  }
};

}  // namespace

TEST(VertexImprovement, CapOverAKeptTriangleIsSplitUnderItsApex) {
  // Below, one tet to a vertex far under the triangle: the split at d's foot is good on
  // both sides.
  CapOverInterface x(0.01);
  const Entity w = x.m.createVertex(Vec3(0.3, 0.3, -1), EntityId{2, 2});
  x.addBelow({{x.a, x.b, w}, {x.b, x.c, w}, {x.c, x.a, w}});
  x.addTetIn(x.a, x.b, x.c, w, 1);
  ASSERT_GT(maxDihedral(x.m), 175.0) << "the case must start with a cap";
  const double before = meshVolume(x.m);
  const volume::VertexImprovementStats s = volume::improveByVertices(x.m, x.options());
  EXPECT_EQ(s.bad, 1);
  EXPECT_EQ(s.moved, 0);
  EXPECT_EQ(s.inserted, 0);
  EXPECT_EQ(s.splitFaces, 1);
  EXPECT_EQ(s.left, 0);
  EXPECT_LT(maxDihedral(x.m), 170.0);
  EXPECT_NEAR(meshVolume(x.m), before, 1e-12);
  // abc is three triangles on the interface around one new vertex there, under d.
  EXPECT_FALSE(x.m.findEntity(Topo::Triangle, std::array{x.a, x.b, x.c}).valid());
  EXPECT_EQ(x.interfaceTriangles(), 3);
  const std::vector<Entity> split = x.splitPoints();
  ASSERT_EQ(split.size(), 1u);
  EXPECT_EQ(x.m.point(split[0]).z(), 0.0);
  EXPECT_EQ(x.m.param(split[0]), Vec2(x.m.point(split[0]).x(), x.m.point(split[0]).y()));
  EXPECT_EQ(x.m.count(Topo::Tet), 9);  // the three layer tets, and three on each side
  const mesh::VerifyReport r = mesh::verify(x.m);
  EXPECT_TRUE(r.ok()) << r.summary();
}

TEST(VertexImprovement, CapSplitNeedsGeometryLayersAndNoFixedTetAcross) {
  enum Variant { kNoGeometry, kNoLayers, kFixedAcross };
  for (const Variant variant : {kNoGeometry, kNoLayers, kFixedAcross}) {
    CapOverInterface x(0.01);
    const Entity w = x.m.createVertex(Vec3(0.3, 0.3, -1), EntityId{2, 2});
    x.addBelow({{x.a, x.b, w}, {x.b, x.c, w}, {x.c, x.a, w}});
    const Entity below = x.addTetIn(x.a, x.b, x.c, w, 1);
    volume::VertexImprovementOptions o = x.options();
    if (variant == kNoGeometry) o.closestPoint = {};
    // A fill without layers keeps the walls as Gmsh made them (d is free to move then).
    if (variant == kNoLayers) o.isFixed = {};
    // The tet below is a boundary layer's too: the triangle on it must stay.
    if (variant == kFixedAcross) {
      std::vector<Entity> fixed = x.layer;
      fixed.push_back(below);
      o.isFixed = [fixed](Entity t) { return std::find(fixed.begin(), fixed.end(), t) != fixed.end(); };
    }
    const volume::VertexImprovementStats s = volume::improveByVertices(x.m, o);
    EXPECT_GE(s.bad, 1) << variant;
    EXPECT_EQ(s.splitFaces, 0) << variant;
    if (variant != kNoLayers) EXPECT_GE(s.left, 1) << variant;
    EXPECT_TRUE(x.m.findEntity(Topo::Triangle, std::array{x.a, x.b, x.c}).valid()) << variant;
    EXPECT_TRUE(x.splitPoints().empty()) << variant;
  }
}

TEST(VertexImprovement, CapSplitCappingTheTetAcrossInsertsAVertexThere) {
  // Below, the first node w of a layer under corner b: any split point inside abc caps
  // the new tet a-x-c-w (x lies inside the triangle a, c, w seen from above). Region 1
  // goes on below face acw to z, so a vertex inserted there takes that cap out.
  CapOverInterface x(0.01);
  const Entity w = x.m.createVertex(Vec3(1, 0, -0.02), EntityId{2, 2});
  const Entity z = x.m.createVertex(Vec3(0.3, 0.3, -1), EntityId{2, 2});
  x.addBelow({{x.a, x.b, w}, {x.b, x.c, w}, {x.a, w, z}, {x.c, w, z}, {x.a, x.c, z}});
  x.addTetIn(x.a, x.b, x.c, w, 1);
  x.addTetIn(x.a, x.c, w, z, 1);
  ASSERT_GT(maxDihedral(x.m), 175.0);
  const double before = meshVolume(x.m);
  const volume::VertexImprovementStats s = volume::improveByVertices(x.m, x.options());
  EXPECT_EQ(s.splitFaces, 1);
  EXPECT_GE(s.inserted, 1);
  EXPECT_EQ(s.left, 0);
  EXPECT_LT(maxDihedral(x.m), 170.0);
  EXPECT_NEAR(meshVolume(x.m), before, 1e-12);
  EXPECT_EQ(x.interfaceTriangles(), 3);
  const mesh::VerifyReport r = mesh::verify(x.m);
  EXPECT_TRUE(r.ok()) << r.summary();
}

TEST(VertexImprovement, CapSplitThatCapsTheTetAcrossIsUndoneWithoutAnInsertionThatHelps) {
  // As above, but region 1 is the one tet abcw, all its other faces kept: no vertex
  // inserted below can take the new cap out, so the split is undone and abc is back.
  CapOverInterface x(0.01);
  const Entity w = x.m.createVertex(Vec3(1, 0, -0.02), EntityId{2, 2});
  x.addBelow({{x.a, x.b, w}, {x.b, x.c, w}, {x.c, x.a, w}});
  x.addTetIn(x.a, x.b, x.c, w, 1);
  const volume::VertexImprovementStats s = volume::improveByVertices(x.m, x.options());
  EXPECT_EQ(s.splitFaces, 0);
  EXPECT_EQ(s.left, 1);
  EXPECT_TRUE(x.m.findEntity(Topo::Triangle, std::array{x.a, x.b, x.c}).valid());
  EXPECT_TRUE(x.splitPoints().empty());
  EXPECT_EQ(x.m.count(Topo::Tet), 5);
  const mesh::VerifyReport r = mesh::verify(x.m);
  EXPECT_TRUE(r.ok()) << r.summary();
}
