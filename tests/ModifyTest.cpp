// Local modifications of Appendix A on small hand-built meshes: each operation keeps
// verify() true with the expected counts, keeps boundary orientation and classification,
// and each refusal Appendix A asks for leaves the mesh exactly as it was.
#include <gtest/gtest.h>

#include <cmath>

#include "common/Predicates.h"
#include "mesh/Modify.h"
#include "mesh/Quality.h"
#include "MeshTestUtil.h"

using namespace galm;
using namespace galm::mesh;
using namespace galm::mesh::test;

namespace {

constexpr EntityId kF2{2, 2};
constexpr EntityId kV0{0, 0};

// A ring of n tets (top, bottom, c_i, c_i+1) around the interior edge (top, bottom); the ring
// runs clockwise seen from the top, which makes those tets positive.
struct Ring {
  Mesh mesh;
  std::vector<Entity> v;  // top, bottom, c_0 .. c_{n-1}
  Entity top() const { return v[0]; }
  Entity bottom() const { return v[1]; }
  Entity c(int i) const { return v[2 + i]; }
  Entity axis() const { return mesh.findEdge(v[0], v[1]); }
};

// `span` is the angle the ring covers (2 pi: closed; pi: a half ring whose ends are on y=0).
void buildRing(Ring& r, int n, double h, double span = 2 * M_PI, double bottomZ = 0) {
  const bool closed = span == 2 * M_PI;
  std::vector<Vec3> pts{{0, 0, h}, {0, 0, bottomZ == 0 ? -h : bottomZ}};
  const int count = closed ? n : n + 1;
  for (int i = 0; i < count; ++i) {
    const double t = -span * i / n;
    pts.emplace_back(std::cos(t), std::sin(t), 0);
  }
  r.v = makeVertices(r.mesh, pts, kF0);
  std::vector<std::array<int, 4>> tets;
  for (int i = 0; i < n; ++i) tets.push_back({0, 1, 2 + i, 2 + (closed ? (i + 1) % n : i + 1)});
  buildClosedTets(r.mesh, r.v, tets);
}

double worstQuality(const Mesh& mesh) {
  double q = 2;
  for (Entity t : mesh.entities(3)) {
    EntityList v = mesh.vertices(t);
    q = std::min(q, tetQuality(mesh.point(v[0]), mesh.point(v[1]), mesh.point(v[2]),
                               mesh.point(v[3])));
  }
  return q;
}

Vec3 faceNormal(const Mesh& mesh, Entity f) {
  EntityList v = mesh.vertices(f);
  return triangleNormal(mesh.point(v[0]), mesh.point(v[1]), mesh.point(v[2]));
}

// Every triangle on `face` has a normal within 1e-9 of direction n.
void expectNormals(const Mesh& mesh, EntityId face, const Vec3& n) {
  for (Entity f : mesh.entities(2)) {
    if (mesh.classification(f) == face) {
      EXPECT_GT(faceNormal(mesh, f).dot(n), 1 - 1e-9);
    }
  }
}

// Single tet (0,0,0) (1,0,0) (0,1,0) (0,0,1) with its surface on F0.
void buildTet(Mesh& mesh, std::vector<Entity>& v) {
  v = makeVertices(mesh, {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}}, kF0);
  buildClosedTets(mesh, v, {{0, 1, 2, 3}});
}

// Kite a=(-1,0) b=(0,-s) c=(1,0) d=(0,s) in z=0 split by diagonal (a, c): triangles
// (a, b, c) and (a, c, d), normals +z, corners on model vertices, border on model edges.
struct Kite {
  Mesh mesh;
  Entity a, b, c, d;
};
void buildKite(Kite& k, double s, double dy = 0) {
  k.a = k.mesh.createVertex(Vec3(-1, 0, 0), EntityId{0, 0});
  k.b = k.mesh.createVertex(Vec3(0, -s, 0), EntityId{0, 1});
  k.c = k.mesh.createVertex(Vec3(1, dy, 0), EntityId{0, 2});
  k.d = k.mesh.createVertex(Vec3(0, s, 0), EntityId{0, 3});
  k.mesh.buildEntity(Topo::Triangle, kF0, std::array{k.a, k.b, k.c});
  k.mesh.buildEntity(Topo::Triangle, kF0, std::array{k.a, k.c, k.d});
  int tag = 0;
  for (auto [x, y] : {std::pair{k.a, k.b}, {k.b, k.c}, {k.c, k.d}, {k.d, k.a}})
    k.mesh.reclassify(k.mesh.findEdge(x, y), EntityId{1, tag++});
}

// A fan of 6 triangles on F0 around vertex c, its rim on model edge E0 (a surface mesh).
struct Fan {
  Mesh mesh;
  Entity center;
  std::vector<Entity> rim;
};
void buildFan(Fan& f, double tipZ = 0) {
  f.center = f.mesh.createVertex(Vec3(0, 0, tipZ), kF0);
  for (int i = 0; i < 6; ++i) {
    const double t = 2 * M_PI * i / 6;
    f.rim.push_back(f.mesh.createVertex(Vec3(std::cos(t), std::sin(t), 0), kE0));
  }
  for (int i = 0; i < 6; ++i)
    f.mesh.buildEntity(Topo::Triangle, kF0, std::array{f.center, f.rim[i], f.rim[(i + 1) % 6]});
  for (int i = 0; i < 6; ++i) f.mesh.reclassify(f.mesh.findEdge(f.rim[i], f.rim[(i + 1) % 6]), kE0);
}

}  // namespace

// ---- splits ----------------------------------------------------------------------------

TEST(Split, RegionSplitMakesFourTets) {
  Mesh mesh;
  std::vector<Entity> v;
  buildTet(mesh, v);
  Snapshot before = snapshot(mesh);
  EXPECT_FALSE(splitRegion(mesh, mesh.entities(3)[0], Vec3(1, 1, 1)).has_value())
      << "a point outside the tet would invert it";
  EXPECT_EQ(snapshot(mesh), before);
  auto m = splitRegion(mesh, mesh.entities(3)[0], Vec3(0.25, 0.25, 0.25));
  ASSERT_TRUE(m.has_value());
  EXPECT_EQ(mesh.classification(*m), kR0);
  EXPECT_EQ(mesh.count(Topo::Vertex), 5);
  EXPECT_EQ(mesh.count(Topo::Edge), 10);
  EXPECT_EQ(mesh.count(Topo::Triangle), 10);
  EXPECT_EQ(mesh.count(Topo::Tet), 4);
  EXPECT_EQ(mesh.up(*m).size(), 4u);
  for (Entity e : mesh.up(*m)) EXPECT_EQ(mesh.classification(e), kR0);
  for (Entity f : mesh.entities(2))
    EXPECT_EQ(mesh.classification(f), mesh.up(f).size() == 1 ? kF0 : kR0);
  EXPECT_TRUE(verify(mesh).ok()) << verify(mesh).summary();
}

TEST(Split, EdgeSplitAroundABoundaryEdge) {
  Mesh mesh;
  auto v = makeVertices(mesh, {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}, {0, 0, -1}}, kF0);
  buildClosedTets(mesh, v, {{0, 1, 2, 3}, {0, 2, 1, 4}});
  Entity edge = mesh.findEdge(v[0], v[1]);
  ASSERT_EQ(mesh.up(edge).size(), 3u);
  Snapshot before = snapshot(mesh);
  // Pulled far off the boundary the triangles would turn and the tets invert.
  EXPECT_FALSE(splitEdge(mesh, edge, Vec3(0.5, -0.2, 2), Vec2(0.5, 0)).has_value());
  EXPECT_EQ(snapshot(mesh), before);
  auto m = splitEdge(mesh, edge, Vec3(0.5, 0, 0), Vec2(0.5, 0));
  ASSERT_TRUE(m.has_value());
  EXPECT_FALSE(mesh.findEdge(v[0], v[1]).valid());
  EXPECT_EQ(mesh.classification(*m), kF0);
  EXPECT_EQ(mesh.param(*m), Vec2(0.5, 0));
  EXPECT_EQ(mesh.count(Topo::Vertex), 6);
  EXPECT_EQ(mesh.count(Topo::Edge), 13);
  EXPECT_EQ(mesh.count(Topo::Triangle), 12);
  EXPECT_EQ(mesh.count(Topo::Tet), 4);
  // Halves and the edges to the opposite vertices inherit the split entities' classes.
  EXPECT_EQ(mesh.classification(mesh.findEdge(v[0], *m)), kF0);
  EXPECT_EQ(mesh.classification(mesh.findEdge(*m, v[1])), kF0);
  EXPECT_EQ(mesh.classification(mesh.findEdge(*m, v[2])), kR0);
  EXPECT_EQ(mesh.classification(mesh.findEdge(*m, v[3])), kF0);
  Entity inner[3] = {*m, v[2], v[3]};
  EXPECT_EQ(mesh.classification(mesh.findEntity(Topo::Triangle, inner)), kR0);
  // The four boundary halves keep their parents' outward normals (-y side for two of them).
  for (Entity f : mesh.entities(2)) {
    if (mesh.classification(f) != kF0) continue;
    EntityList fv = mesh.vertices(f);
    if (std::find(fv.begin(), fv.end(), *m) == fv.end()) continue;
    EXPECT_LT(faceNormal(mesh, f).y(), -0.99) << "boundary halves lie in y=0, outward -y";
  }
  EXPECT_TRUE(verify(mesh).ok()) << verify(mesh).summary();
}

TEST(Split, FaceSplitOnBoundaryAndInside) {
  Mesh mesh;
  auto v = makeVertices(mesh, {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}, {0, 0, -1}}, kF0);
  auto tets = buildClosedTets(mesh, v, {{0, 1, 2, 3}, {0, 2, 1, 4}});
  Entity shared = mesh.down(tets[0], 0);
  Snapshot before = snapshot(mesh);
  EXPECT_FALSE(splitFace(mesh, shared, Vec3(2, 2, 0), Vec2::Zero()).has_value());
  EXPECT_EQ(snapshot(mesh), before);
  auto m = splitFace(mesh, shared, Vec3(0.3, 0.3, 0), Vec2::Zero());
  ASSERT_TRUE(m.has_value());
  EXPECT_EQ(mesh.classification(*m), kR0);
  EXPECT_EQ(mesh.count(Topo::Tet), 6);
  EXPECT_EQ(mesh.count(Topo::Triangle), 6 + 3 + 3 + 3);
  EXPECT_EQ(mesh.count(Topo::Edge), 9 + 5);
  EXPECT_TRUE(verify(mesh).ok()) << verify(mesh).summary();
  // A boundary face: the 3 new triangles stay on F0 with the parent's normal (0,0,-1)...
  Entity bottom = mesh.findEntity(Topo::Triangle, std::array{v[0], v[1], v[4]});
  ASSERT_TRUE(bottom.valid());
  const Vec3 n = faceNormal(mesh, bottom);
  auto w = splitFace(mesh, bottom, Vec3(0.3, 0, -0.3), Vec2(0.3, 0.3));
  ASSERT_TRUE(w.has_value());
  EXPECT_EQ(mesh.classification(*w), kF0);
  EXPECT_EQ(mesh.count(Topo::Tet), 6 + 2);  // the one tet on the face becomes three
  int onF0 = 0;
  for (Entity f : mesh.computeAdjacent(*w, 2))
    if (mesh.classification(f) == kF0) {
      ++onF0;
      EXPECT_GT(faceNormal(mesh, f).dot(n), 1 - 1e-9);
    }
  EXPECT_EQ(onF0, 3);
  EXPECT_TRUE(verify(mesh).ok()) << verify(mesh).summary();
}

// ---- volume edge swap -----------------------------------------------------------------

class InteriorSwap : public ::testing::TestWithParam<int> {};

TEST_P(InteriorSwap, RingOfNTets) {
  const int n = GetParam();
  Ring r;
  buildRing(r, n, n <= 5 ? 1.5 : 3.0);  // a long axis: the swap improves the worst tet
  ASSERT_TRUE(verify(r.mesh).ok()) << verify(r.mesh).summary();
  ASSERT_EQ(r.mesh.classification(r.axis()), kR0);
  const double q0 = worstQuality(r.mesh);
  ASSERT_TRUE(swapEdge(r.mesh, r.axis()));
  EXPECT_FALSE(r.axis().valid());
  EXPECT_EQ(r.mesh.count(Topo::Tet), 2 * (n - 2));
  EXPECT_EQ(r.mesh.count(Topo::Edge), 3 * n + n - 3);
  EXPECT_EQ(r.mesh.count(Topo::Triangle), 2 * n + (n - 2) + 2 * (n - 3));
  EXPECT_GT(worstQuality(r.mesh), q0);
  for (Entity t : r.mesh.entities(3)) EXPECT_EQ(r.mesh.classification(t), kR0);
  EXPECT_TRUE(verify(r.mesh).ok()) << verify(r.mesh).summary();
}

INSTANTIATE_TEST_SUITE_P(Swap, InteriorSwap, ::testing::Values(3, 4, 5, 6, 8));

TEST(Swap, RingOfTenIsAtLeastAsGoodAsAFan) {
  // A regular ring of 10: the ears bound every triangulation's quality, so the swap is not
  // an improvement; unconditionally it must still be the best triangulation (>= a fan's).
  const int n = 10;
  Ring r;
  buildRing(r, n, 3.0);
  double fan = 2;
  for (int j = 1; j + 1 < n; ++j) {
    const Vec3 &p0 = r.mesh.point(r.c(0)), &pj = r.mesh.point(r.c(j)),
               &pk = r.mesh.point(r.c(j + 1));
    fan = std::min({fan, tetQuality(p0, pj, pk, r.mesh.point(r.bottom())),
                    tetQuality(pj, p0, pk, r.mesh.point(r.top()))});
  }
  Snapshot before = snapshot(r.mesh);
  EXPECT_FALSE(swapEdge(r.mesh, r.axis()));
  EXPECT_EQ(snapshot(r.mesh), before);
  ModifyOptions any;
  any.swapRequiresImprovement = false;
  ASSERT_TRUE(swapEdge(r.mesh, r.axis(), any));
  EXPECT_EQ(r.mesh.count(Topo::Tet), 2 * (n - 2));
  EXPECT_GE(worstQuality(r.mesh), fan - 1e-12);
  EXPECT_TRUE(verify(r.mesh).ok()) << verify(r.mesh).summary();
}

// A new edge the caller refuses is in no retriangulation: a ring of 4 has two (one
// diagonal each); refusing one diagonal leaves the other; refusing both, no swap.
TEST(Swap, RefusedNewEdgesAreNotMade) {
  Ring r;
  buildRing(r, 4, 1.5);
  Snapshot before = snapshot(r.mesh);
  ModifyOptions none;
  none.swapRequiresImprovement = false;
  none.allowNewEdge = [](Entity, Entity) { return false; };
  EXPECT_FALSE(swapEdge(r.mesh, r.axis(), none));
  EXPECT_EQ(snapshot(r.mesh), before);
  ModifyOptions notFirst = none;
  const Entity c0 = r.c(0), c2 = r.c(2);
  notFirst.allowNewEdge = [&](Entity u, Entity w) {
    return !((u == c0 && w == c2) || (u == c2 && w == c0));
  };
  ASSERT_TRUE(swapEdge(r.mesh, r.axis(), notFirst));
  EXPECT_FALSE(r.mesh.findEdge(c0, c2).valid());
  EXPECT_TRUE(r.mesh.findEdge(r.c(1), r.c(3)).valid());
  EXPECT_TRUE(verify(r.mesh).ok()) << verify(r.mesh).summary();
}

TEST(Swap, InteriorEdgeNeedsImprovementAndValidity) {
  // A flat ring (short axis): every swap is valid but worse.
  Ring flat;
  buildRing(flat, 4, 0.3);
  Snapshot before = snapshot(flat.mesh);
  EXPECT_FALSE(swapEdge(flat.mesh, flat.axis()));
  EXPECT_EQ(snapshot(flat.mesh), before);
  ModifyOptions any;
  any.swapRequiresImprovement = false;
  EXPECT_TRUE(swapEdge(flat.mesh, flat.axis(), any));
  EXPECT_EQ(flat.mesh.count(Topo::Tet), 4);
  EXPECT_TRUE(verify(flat.mesh).ok()) << verify(flat.mesh).summary();
  // Bottom above the ring's plane: the ring polygon can only be filled by inverted tets.
  Ring dent;
  buildRing(dent, 3, 2.0, 2 * M_PI, 0.5);
  ASSERT_TRUE(verify(dent.mesh).ok()) << verify(dent.mesh).summary();
  before = snapshot(dent.mesh);
  EXPECT_FALSE(swapEdge(dent.mesh, dent.axis(), any));
  EXPECT_EQ(snapshot(dent.mesh), before);
  // A boundary edge on F0 between two boundary triangles is refused for a model edge.
  Entity rim = dent.mesh.findEdge(dent.c(0), dent.c(1));
  dent.mesh.reclassify(rim, kE0);
  before = snapshot(dent.mesh);
  EXPECT_FALSE(swapEdge(dent.mesh, rim, any));
  EXPECT_EQ(snapshot(dent.mesh), before);
  dent.mesh.reclassify(rim, kF0);
  EXPECT_TRUE(verify(dent.mesh).ok()) << verify(dent.mesh).summary();
}

TEST(Swap, EdgeOnTwoManifoldModelFace) {
  // Half ring of 3 tets on the y <= 0 side: the axis lies on the plane model face F1.
  Ring r;
  buildRing(r, 3, 3.0, M_PI);
  Entity s = r.c(0), t = r.c(3);
  for (Entity f : r.mesh.up(r.axis()))
    if (r.mesh.up(f).size() == 1) r.mesh.reclassify(f, kF1);
  r.mesh.reclassify(r.axis(), kF1);
  for (Entity x : {s, t})
    for (Entity end : {r.top(), r.bottom()}) r.mesh.reclassify(r.mesh.findEdge(x, end), kE0);
  for (Entity x : {s, t, r.top(), r.bottom()}) r.mesh.reclassify(x, kE0);
  ASSERT_TRUE(verify(r.mesh).ok()) << verify(r.mesh).summary();
  const Vec3 outward(0, 1, 0);
  expectNormals(r.mesh, kF1, outward);
  // Rule 1 of A.4: an edge on a model edge is never swapped.
  Snapshot before = snapshot(r.mesh);
  EXPECT_FALSE(swapEdge(r.mesh, r.mesh.findEdge(s, r.top())));
  EXPECT_EQ(snapshot(r.mesh), before);

  const double q0 = worstQuality(r.mesh);
  ASSERT_TRUE(swapEdge(r.mesh, r.axis()));
  EXPECT_FALSE(r.axis().valid());
  EXPECT_EQ(r.mesh.count(Topo::Tet), 2 * (3 - 1));
  Entity fresh = r.mesh.findEdge(s, t);
  ASSERT_TRUE(fresh.valid());
  EXPECT_EQ(r.mesh.classification(fresh), kF1);
  int onF1 = 0;
  for (Entity f : r.mesh.up(fresh)) onF1 += r.mesh.classification(f) == kF1;
  EXPECT_EQ(onF1, 2);
  expectNormals(r.mesh, kF1, outward);
  EXPECT_GT(worstQuality(r.mesh), q0);
  EXPECT_TRUE(verify(r.mesh).ok()) << verify(r.mesh).summary();
}

TEST(Swap, EdgeOnInterfaceFace) {
  // Ring of 4 around the axis; the plane y=0 is the interface F2 between R0 (y<0) and R1.
  Mesh mesh;
  auto v = makeVertices(mesh, {{0, 0, 1.5}, {0, 0, -1.5}, {1, 0, 0}, {0, -1, 0}, {-1, 0, 0},
                               {0, 1, 0}},
                        kF0);
  const std::array<std::array<int, 4>, 4> tets{
      {{0, 1, 2, 3}, {0, 1, 3, 4}, {0, 1, 4, 5}, {0, 1, 5, 2}}};
  for (int i = 0; i < 4; ++i) {
    Entity vs[4] = {v[tets[i][0]], v[tets[i][1]], v[tets[i][2]], v[tets[i][3]]};
    mesh.buildEntity(Topo::Tet, i < 2 ? kR0 : kR1, vs);
  }
  for (Entity f : mesh.entities(2)) {
    if (mesh.up(f).size() != 1) continue;
    const EntityId face = mesh.classification(mesh.up(f)[0]) == kR0 ? kF0 : kF1;
    mesh.reclassify(f, face);
    for (Entity e : mesh.downs(f)) mesh.reclassify(e, face);
    for (Entity x : mesh.vertices(f)) mesh.reclassify(x, face);
  }
  Entity axis = mesh.findEdge(v[0], v[1]);
  for (Entity f : mesh.up(axis)) {
    EntityList fv = mesh.vertices(f);
    if (std::find(fv.begin(), fv.end(), v[2]) != fv.end() ||
        std::find(fv.begin(), fv.end(), v[4]) != fv.end())
      mesh.reclassify(f, kF2);
  }
  mesh.reclassify(axis, kF2);
  for (Entity x : {v[2], v[4]})
    for (Entity end : {v[0], v[1]}) mesh.reclassify(mesh.findEdge(x, end), kE0);
  for (int i : {0, 1, 2, 4}) mesh.reclassify(v[i], kE0);
  ASSERT_TRUE(verify(mesh).ok()) << verify(mesh).summary();
  Vec3 n;
  for (Entity f : mesh.up(axis))
    if (mesh.classification(f) == kF2) n = faceNormal(mesh, f);
  expectNormals(mesh, kF2, n);

  ModifyOptions any;
  any.swapRequiresImprovement = false;
  ASSERT_TRUE(swapEdge(mesh, axis, any));
  EXPECT_EQ(mesh.count(Topo::Tet), 4);
  Entity fresh = mesh.findEdge(v[2], v[4]);
  ASSERT_TRUE(fresh.valid());
  EXPECT_EQ(mesh.classification(fresh), kF2);
  for (Entity f : mesh.up(fresh)) {
    if (mesh.classification(f) == kF2) {
      EXPECT_EQ(mesh.up(f).size(), 2u);
    }
  }
  expectNormals(mesh, kF2, n);
  // Each side keeps its region.
  for (Entity t : mesh.entities(3)) {
    EntityList tv = mesh.vertices(t);
    const bool south = std::find(tv.begin(), tv.end(), v[3]) != tv.end();
    EXPECT_EQ(mesh.classification(t), south ? kR0 : kR1);
  }
  EXPECT_TRUE(verify(mesh).ok()) << verify(mesh).summary();
}

// ---- surface edge swap ----------------------------------------------------------------

TEST(Swap, SurfaceQuadOfTwoTriangles) {
  Kite k;
  buildKite(k, 0.5);
  ASSERT_TRUE(verify(k.mesh).ok()) << verify(k.mesh).summary();
  Entity diag = k.mesh.findEdge(k.a, k.c);
  ASSERT_TRUE(swapEdge(k.mesh, diag));
  EXPECT_FALSE(k.mesh.findEdge(k.a, k.c).valid());
  Entity fresh = k.mesh.findEdge(k.b, k.d);
  ASSERT_TRUE(fresh.valid());
  EXPECT_EQ(k.mesh.classification(fresh), kF0);
  EXPECT_EQ(k.mesh.count(Topo::Triangle), 2);
  EXPECT_EQ(k.mesh.count(Topo::Edge), 5);
  expectNormals(k.mesh, kF0, Vec3(0, 0, 1));
  // Swapping back makes the long diagonal again: worse, so refused by default.
  Snapshot before = snapshot(k.mesh);
  EXPECT_FALSE(swapEdge(k.mesh, fresh));
  EXPECT_EQ(snapshot(k.mesh), before);
  // Border edges are on model edges.
  EXPECT_FALSE(swapEdge(k.mesh, k.mesh.findEdge(k.a, k.b)));
  EXPECT_EQ(snapshot(k.mesh), before);
  EXPECT_TRUE(verify(k.mesh).ok()) << verify(k.mesh).summary();
}

TEST(Swap, SurfaceSwapRefusedWhenNormalsTurn) {
  // c pulled inside the triangle (a, b, d): the other diagonal would fold the surface.
  Kite k;
  buildKite(k, 1.0);
  k.mesh.setPoint(k.c, Vec3(-0.5, 0, 0), Vec2::Zero());
  ASSERT_TRUE(verify(k.mesh).ok());
  ModifyOptions any;
  any.swapRequiresImprovement = false;
  Snapshot before = snapshot(k.mesh);
  EXPECT_FALSE(swapEdge(k.mesh, k.mesh.findEdge(k.a, k.c), any));
  EXPECT_EQ(snapshot(k.mesh), before);
  // A square: both diagonals are as good, so only an unconditional swap happens.
  Kite sq;
  buildKite(sq, 1.0);
  before = snapshot(sq.mesh);
  EXPECT_FALSE(swapEdge(sq.mesh, sq.mesh.findEdge(sq.a, sq.c)));
  EXPECT_EQ(snapshot(sq.mesh), before);
  EXPECT_TRUE(swapEdge(sq.mesh, sq.mesh.findEdge(sq.a, sq.c), any));
  expectNormals(sq.mesh, kF0, Vec3(0, 0, 1));
  EXPECT_TRUE(verify(sq.mesh).ok()) << verify(sq.mesh).summary();
}

// ---- edge collapse --------------------------------------------------------------------

TEST(Collapse, InteriorVertexIntoBoundaryVertex) {
  Mesh mesh;
  std::vector<Entity> v;
  buildTet(mesh, v);
  auto m = splitRegion(mesh, mesh.entities(3)[0], Vec3(0.2, 0.2, 0.2));
  ASSERT_TRUE(m.has_value());
  Entity edge = mesh.findEdge(*m, v[0]);
  // Rule 2a: a boundary vertex is never merged into an interior one.
  Snapshot before = snapshot(mesh);
  EXPECT_FALSE(collapseEdge(mesh, edge, v[0]));
  EXPECT_EQ(snapshot(mesh), before);
  ASSERT_TRUE(collapseEdge(mesh, edge, *m));
  EXPECT_EQ(mesh.count(Topo::Vertex), 4);
  EXPECT_EQ(mesh.count(Topo::Edge), 6);
  EXPECT_EQ(mesh.count(Topo::Triangle), 4);
  EXPECT_EQ(mesh.count(Topo::Tet), 1);
  EXPECT_EQ(mesh.vertices(mesh.entities(3)[0]).size(), 4);
  EXPECT_GT(worstQuality(mesh), 0.0);
  EXPECT_TRUE(verify(mesh).ok()) << verify(mesh).summary();
}

TEST(Collapse, Rule4InVolumes) {
  // Single tet: faces (a,c,d) and (b,c,d) bound the tet but are both on the model face.
  Mesh mesh;
  std::vector<Entity> v;
  buildTet(mesh, v);
  Snapshot before = snapshot(mesh);
  EXPECT_FALSE(collapseEdge(mesh, mesh.findEdge(v[0], v[1]), v[0]));
  EXPECT_EQ(snapshot(mesh), before);
  // After a region split, faces (0,2,3) and (1,2,3) no longer bound a region.
  ASSERT_TRUE(splitRegion(mesh, mesh.entities(3)[0], Vec3(0.2, 0.2, 0.2)).has_value());
  before = snapshot(mesh);
  EXPECT_FALSE(collapseEdge(mesh, mesh.findEdge(v[0], v[1]), v[0]));
  EXPECT_EQ(snapshot(mesh), before);
  EXPECT_TRUE(verify(mesh).ok()) << verify(mesh).summary();
}

TEST(Collapse, Rules1And2InVolumes) {
  Ring r;
  buildRing(r, 4, 1.0);
  // Rule 1: both ends on F0 but the edge inside the region.
  Snapshot before = snapshot(r.mesh);
  EXPECT_FALSE(collapseEdge(r.mesh, r.axis(), r.bottom()));
  EXPECT_EQ(snapshot(r.mesh), before);
  // Rule 2b: removing a vertex on F0 into one on a model vertex along an interior edge.
  r.mesh.reclassify(r.top(), kV0);
  before = snapshot(r.mesh);
  EXPECT_FALSE(collapseEdge(r.mesh, r.axis(), r.bottom()));
  EXPECT_EQ(snapshot(r.mesh), before);
  // And the other way round rule 2a forbids it (a model vertex is of lower order).
  EXPECT_FALSE(collapseEdge(r.mesh, r.axis(), r.top()));
  EXPECT_EQ(snapshot(r.mesh), before);
  EXPECT_TRUE(verify(r.mesh).ok()) << verify(r.mesh).summary();
}

TEST(Collapse, BoundaryCollapseRefusedWhenBoundaryTurns) {
  // Collapsing the top of the ring into a ring vertex passes rules 1-4 but flattens the
  // boundary cone onto the ring's plane (45 degrees of normal turn).
  Ring r;
  buildRing(r, 4, 1.0);
  Entity edge = r.mesh.findEdge(r.top(), r.c(0));
  Snapshot before = snapshot(r.mesh);
  EXPECT_FALSE(collapseEdge(r.mesh, edge, r.top()));
  EXPECT_EQ(snapshot(r.mesh), before);
  ModifyOptions loose;
  loose.maxNormalTurnDegrees = 60;
  ASSERT_TRUE(collapseEdge(r.mesh, edge, r.top(), loose));
  EXPECT_EQ(r.mesh.count(Topo::Vertex), 5);
  EXPECT_EQ(r.mesh.count(Topo::Tet), 2);
  EXPECT_TRUE(verify(r.mesh).ok()) << verify(r.mesh).summary();
}

TEST(Collapse, SurfaceFan) {
  Fan f;
  buildFan(f);
  ASSERT_TRUE(verify(f.mesh).ok()) << verify(f.mesh).summary();
  Entity spoke = f.mesh.findEdge(f.center, f.rim[0]);
  // A vertex on a model edge is not collapsed into the face's interior (rule 2a).
  Snapshot before = snapshot(f.mesh);
  EXPECT_FALSE(collapseEdge(f.mesh, spoke, f.rim[0]));
  EXPECT_EQ(snapshot(f.mesh), before);
  ASSERT_TRUE(collapseEdge(f.mesh, spoke, f.center));
  EXPECT_EQ(f.mesh.count(Topo::Vertex), 6);
  EXPECT_EQ(f.mesh.count(Topo::Edge), 9);
  EXPECT_EQ(f.mesh.count(Topo::Triangle), 4);
  expectNormals(f.mesh, kF0, Vec3(0, 0, 1));
  for (Entity e : f.mesh.up(f.rim[0])) {
    const EntityId on = f.mesh.classification(e);
    EXPECT_TRUE(on == kE0 || on == kF0);
  }
  // A rim edge, both ends and the edge on E0 (rule 1): the rim edge (r1, r2) merges into the
  // spoke (r0, r2), which becomes the model edge's discretisation.
  ASSERT_TRUE(collapseEdge(f.mesh, f.mesh.findEdge(f.rim[0], f.rim[1]), f.rim[1]));
  EXPECT_EQ(f.mesh.count(Topo::Vertex), 5);
  EXPECT_EQ(f.mesh.count(Topo::Edge), 7);
  EXPECT_EQ(f.mesh.count(Topo::Triangle), 3);
  EXPECT_EQ(f.mesh.classification(f.mesh.findEdge(f.rim[0], f.rim[2])), kE0);
  expectNormals(f.mesh, kF0, Vec3(0, 0, 1));
  EXPECT_TRUE(verify(f.mesh).ok()) << verify(f.mesh).summary();
}

TEST(Collapse, SurfaceRefusedByNormalTurn) {
  Fan f;
  buildFan(f, 1.0);  // a cone: its triangles lean 45 degrees
  ASSERT_TRUE(verify(f.mesh).ok());
  Snapshot before = snapshot(f.mesh);
  EXPECT_FALSE(collapseEdge(f.mesh, f.mesh.findEdge(f.center, f.rim[0]), f.center));
  EXPECT_EQ(snapshot(f.mesh), before);
  EXPECT_TRUE(verify(f.mesh).ok()) << verify(f.mesh).summary();
}

TEST(Collapse, SurfaceRule3) {
  // A triangular bipyramid's surface: p0 and p1 both link to p2, but (p0, p1, p2) is no face.
  Mesh mesh;
  auto v = makeVertices(mesh, {{0, 0, 1}, {0, 0, -1}, {1, 0, 0}, {-0.5, 0.8, 0}, {-0.5, -0.8, 0}},
                        kF0);
  for (int i = 0; i < 3; ++i) {
    const Entity p = v[2 + i], q = v[2 + (i + 1) % 3];
    mesh.buildEntity(Topo::Triangle, kF0, std::array{v[0], p, q});
    mesh.buildEntity(Topo::Triangle, kF0, std::array{v[1], q, p});
  }
  ASSERT_TRUE(verify(mesh).ok()) << verify(mesh).summary();
  Snapshot before = snapshot(mesh);
  ModifyOptions loose;
  loose.maxNormalTurnDegrees = 180;
  EXPECT_FALSE(collapseEdge(mesh, mesh.findEdge(v[2], v[3]), v[2], loose));
  EXPECT_EQ(snapshot(mesh), before);
  EXPECT_TRUE(verify(mesh).ok()) << verify(mesh).summary();
}

TEST(Collapse, SurfaceRule1) {
  Kite k;
  buildKite(k, 0.5);
  Snapshot before = snapshot(k.mesh);
  // Diagonal between two model vertices, and a border edge between two model vertices.
  EXPECT_FALSE(collapseEdge(k.mesh, k.mesh.findEdge(k.a, k.c), k.a));
  EXPECT_FALSE(collapseEdge(k.mesh, k.mesh.findEdge(k.a, k.b), k.b));
  EXPECT_EQ(snapshot(k.mesh), before);
  EXPECT_TRUE(verify(k.mesh).ok()) << verify(k.mesh).summary();
}

// ---- repositioning --------------------------------------------------------------------

namespace {

// F0 is the plane z = 0 with (u, v) = (x, y); E0 the x axis.
class PlaneGeometry : public EntityGeometry {
 public:
  Vec3 point(EntityId on, const Vec2& p) const override {
    return on.dim == 1 ? Vec3(p.x(), 0, 0) : Vec3(p.x(), p.y(), 0);
  }
  Vec2 period(EntityId) const override { return Vec2::Zero(); }
};

// F0 is the unit cylinder around z, u the angle (period 2 pi), v the height.
class CylinderGeometry : public EntityGeometry {
 public:
  Vec3 point(EntityId, const Vec2& p) const override {
    return Vec3(std::cos(p.x()), std::sin(p.x()), p.y());
  }
  Vec2 period(EntityId) const override { return Vec2(2 * M_PI, 0); }
};

}  // namespace

TEST(Reposition, InteriorVertexBisectsTowardsCurrent) {
  Mesh mesh;
  std::vector<Entity> v;
  buildTet(mesh, v);
  auto m = splitRegion(mesh, mesh.entities(3)[0], Vec3(0.2, 0.2, 0.2));
  ASSERT_TRUE(m.has_value());
  const Vec3 target(0.2, 0.2, 1.4);  // outside: the tets around would invert
  ModifyOptions noBisection;
  noBisection.maxBisections = 0;
  Snapshot before = snapshot(mesh);
  EXPECT_FALSE(repositionVertex(mesh, *m, target, Vec2::Zero(), nullptr, noBisection));
  EXPECT_EQ(snapshot(mesh), before);
  ASSERT_TRUE(repositionVertex(mesh, *m, target, Vec2::Zero(), nullptr));
  // First bisection (0.2, 0.2, 0.8) is still outside (x+y+z > 1); the second is inside.
  EXPECT_NEAR((mesh.point(*m) - Vec3(0.2, 0.2, 0.5)).norm(), 0.0, 1e-15);
  EXPECT_TRUE(verify(mesh).ok()) << verify(mesh).summary();
  // A vertex on a model vertex never moves.
  mesh.reclassify(v[1], kV0);
  EXPECT_FALSE(repositionVertex(mesh, v[1], Vec3(0.9, 0, 0), Vec2::Zero(), nullptr));
  mesh.reclassify(v[1], kF0);
  EXPECT_TRUE(verify(mesh).ok()) << verify(mesh).summary();
}

TEST(Reposition, FaceVertexBisectsInParameterSpace) {
  Mesh mesh;
  std::vector<Entity> v;
  buildTet(mesh, v);
  Entity bottom = mesh.findEntity(Topo::Triangle, std::array{v[0], v[1], v[2]});
  auto w = splitFace(mesh, bottom, Vec3(0.25, 0.25, 0), Vec2(0.25, 0.25));
  ASSERT_TRUE(w.has_value());
  PlaneGeometry plane;
  // Target (1, 1) is outside the triangle; the bisection runs in (u, v): (0.625, 0.625) is
  // still outside, (0.4375, 0.4375) inside.
  ASSERT_TRUE(repositionVertex(mesh, *w, Vec3(1, 1, 0), Vec2(1, 1), &plane));
  EXPECT_NEAR((mesh.param(*w) - Vec2(0.4375, 0.4375)).norm(), 0.0, 1e-15);
  EXPECT_NEAR((mesh.point(*w) - Vec3(0.4375, 0.4375, 0)).norm(), 0.0, 1e-15);
  // Refused without bisections; mesh unchanged.
  ModifyOptions none;
  none.maxBisections = 0;
  Snapshot before = snapshot(mesh);
  EXPECT_FALSE(repositionVertex(mesh, *w, Vec3(1, 1, 0), Vec2(1, 1), &plane, none));
  EXPECT_EQ(snapshot(mesh), before);
  EXPECT_TRUE(verify(mesh).ok()) << verify(mesh).summary();
}

TEST(Reposition, PeriodicFaceTakesTheNearSideOfTheJump) {
  // A fan on the cylinder around u = 0.1; the target u = 2 pi - 0.5 is just across the seam
  // and outside the fan. The plain parameter midpoint (pi - 0.2) is on the far side of the
  // cylinder; A.6 picks mid + half period = 2 pi - 0.2, i.e. angle -0.2, near the vertex.
  CylinderGeometry cyl;
  Mesh mesh;
  const Vec2 c(0.1, 0);
  Entity center = mesh.createVertex(cyl.point(kF0, c), kF0, c);
  std::vector<Entity> rim;
  for (int i = 0; i < 6; ++i) {
    const double t = 2 * M_PI * i / 6;
    const Vec2 p = c + 0.4 * Vec2(std::cos(t), std::sin(t));
    rim.push_back(mesh.createVertex(cyl.point(kF0, p), kE0, p));
  }
  for (int i = 0; i < 6; ++i)
    mesh.buildEntity(Topo::Triangle, kF0, std::array{center, rim[i], rim[(i + 1) % 6]});
  for (int i = 0; i < 6; ++i) mesh.reclassify(mesh.findEdge(rim[i], rim[(i + 1) % 6]), kE0);
  ASSERT_TRUE(verify(mesh).ok()) << verify(mesh).summary();
  for (Entity f : mesh.entities(2)) {  // outward normals
    EntityList fv = mesh.vertices(f);
    ASSERT_GT(faceNormal(mesh, f).dot(mesh.point(fv[0])), 0.5);
  }
  const Vec2 target(2 * M_PI - 0.5, 0);
  ModifyOptions one;
  one.maxBisections = 1;
  ASSERT_TRUE(repositionVertex(mesh, center, cyl.point(kF0, target), target, &cyl, one));
  EXPECT_NEAR(mesh.param(center).x(), 2 * M_PI - 0.2, 1e-12);
  EXPECT_NEAR((mesh.point(center) - Vec3(std::cos(-0.2), std::sin(-0.2), 0)).norm(), 0, 1e-12);
  EXPECT_TRUE(verify(mesh).ok()) << verify(mesh).summary();
}
