// Exact tests of the mesh database: creation from vertices and from down entities, adjacency
// in both directions, findEntity, classification of created sub-entities, deletion with LIFO
// slot reuse, all topologies, and the element measures.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "common/Error.h"
#include "common/Predicates.h"
#include "mesh/Mesh.h"
#include "mesh/Quality.h"
#include "mesh/VertexKeyTable.h"
#include "mesh/Verify.h"
#include "MeshTestUtil.h"

using namespace galm;
using namespace galm::mesh;
using namespace galm::mesh::test;

namespace {

std::vector<int32_t> indices(const EntityList& list) {
  std::vector<int32_t> out;
  for (Entity e : list) out.push_back(e.index);
  return out;
}

const std::vector<Vec3> kTetPoints = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}};

}  // namespace

TEST(Topology, TablesAreConsistent) {
  EXPECT_EQ(dimOf(Topo::Prism), 3);
  EXPECT_EQ(vertexCountOf(Topo::Pyramid), 5);
  EXPECT_EQ(downCountOf(Topo::Prism), 5);
  EXPECT_EQ(downTopoOf(Topo::Prism, 1), Topo::Quad);
  EXPECT_EQ(downTopoOf(Topo::Pyramid, 0), Topo::Quad);
  EXPECT_EQ(edgeCountOf(Topo::Tet), 6);
  EXPECT_EQ(edgeCountOf(Topo::Prism), 9);
  EXPECT_EQ(edgeCountOf(Topo::Pyramid), 8);
  EXPECT_STREQ(nameOf(Topo::Quad), "quad");
  auto f = downVerticesOf(Topo::Tet, 3);
  EXPECT_EQ(std::vector<int>(f.begin(), f.end()), (std::vector<int>{2, 0, 3}));
  auto e = edgeVerticesOf(Topo::Prism, 8);
  EXPECT_EQ(std::vector<int>(e.begin(), e.end()), (std::vector<int>{5, 3}));
  // Every edge of every element is an edge of exactly two of its faces.
  for (Topo t : {Topo::Tet, Topo::Prism, Topo::Pyramid}) {
    for (int i = 0; i < edgeCountOf(t); ++i) {
      auto ev = edgeVerticesOf(t, i);
      int uses = 0;
      for (int j = 0; j < downCountOf(t); ++j) {
        auto fv = downVerticesOf(t, j);
        const int m = int(fv.size());
        for (int k = 0; k < m; ++k) {
          int a = fv[k], b = fv[(k + 1) % m];
          if ((a == ev[0] && b == ev[1]) || (a == ev[1] && b == ev[0])) ++uses;
        }
      }
      EXPECT_EQ(uses, 2) << nameOf(t) << " edge " << i;
    }
  }
}

TEST(Mesh, SingleTetFromVertices) {
  Mesh mesh;
  auto v = makeVertices(mesh, kTetPoints, kR0);
  Entity tet = mesh.buildEntity(Topo::Tet, kR0, v);
  EXPECT_EQ(tet, (Entity{Topo::Tet, 0}));
  EXPECT_EQ(mesh.count(Topo::Vertex), 4);
  EXPECT_EQ(mesh.count(Topo::Edge), 6);
  EXPECT_EQ(mesh.count(Topo::Triangle), 4);
  EXPECT_EQ(mesh.count(Topo::Tet), 1);
  EXPECT_EQ(mesh.countDim(2), 4);
  EXPECT_EQ(indices(mesh.vertices(tet)), (std::vector<int32_t>{0, 1, 2, 3}));
  // Faces in canonical order with the local vertices of Topology.h (outward normals).
  for (int i = 0; i < 4; ++i) {
    Entity f = mesh.down(tet, i);
    EXPECT_EQ(f.topo, Topo::Triangle);
    auto local = downVerticesOf(Topo::Tet, i);
    EXPECT_EQ(indices(mesh.vertices(f)),
              (std::vector<int32_t>{local[0], local[1], local[2]}));
    ASSERT_EQ(mesh.up(f).size(), 1u);
    EXPECT_EQ(mesh.up(f)[0], tet);
    EXPECT_EQ(mesh.classification(f), kR0);
    EXPECT_LT(triangleNormal(mesh.point(mesh.vertices(f)[0]), mesh.point(mesh.vertices(f)[1]),
                             mesh.point(mesh.vertices(f)[2]))
                  .dot(mesh.point(v[int(6 - local[0] - local[1] - local[2])]) -
                       mesh.point(mesh.vertices(f)[0])),
              0.0);
  }
  // Each vertex has 3 edges, each edge 2 faces.
  for (Entity x : v) EXPECT_EQ(mesh.up(x).size(), 3u);
  for (Entity e : mesh.entities(1)) {
    EXPECT_EQ(mesh.up(e).size(), 2u);
    EXPECT_EQ(mesh.classification(e), kR0);
  }
  // findEntity in any order, findEdge both ways.
  Entity perm[4] = {v[3], v[1], v[0], v[2]};
  EXPECT_EQ(mesh.findEntity(Topo::Tet, perm), tet);
  Entity tri[3] = {v[3], v[2], v[1]};
  EXPECT_EQ(mesh.findEntity(Topo::Triangle, tri), mesh.down(tet, 2));
  EXPECT_EQ(mesh.findEdge(v[3], v[2]), mesh.findEdge(v[2], v[3]));
  EXPECT_TRUE(mesh.findEdge(v[3], v[2]).valid());
  Entity wrong[3] = {v[3], v[2], v[2]};
  EXPECT_FALSE(mesh.findEntity(Topo::Triangle, wrong).valid());
  EXPECT_EQ(mesh.computeAdjacent(v[0], 3), (std::vector<Entity>{tet}));
  EXPECT_EQ(mesh.computeAdjacent(v[0], 2).size(), 3u);
  EXPECT_EQ(mesh.computeAdjacent(tet, 1).size(), 6u);
  EXPECT_EQ(mesh.computeAdjacent(tet, 0), v);
  EXPECT_NEAR(mesh.computeDiagonal(), std::sqrt(3.0), 1e-15);
  // A lone tet whose faces are inside the region is not a valid mesh; on a model face it is.
  EXPECT_FALSE(verify(mesh).ok());
  for (Entity f : mesh.entities(2)) mesh.reclassify(f, kF0);
  for (Entity e : mesh.entities(1)) mesh.reclassify(e, kF0);
  for (Entity x : v) mesh.reclassify(x, kF0);
  EXPECT_TRUE(verify(mesh).ok()) << verify(mesh).summary();
}

TEST(Mesh, TwoTetsShareTheirFace) {
  Mesh mesh;
  auto v = makeVertices(mesh, {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}, {0, 0, -1}}, kF0);
  auto tets = buildClosedTets(mesh, v, {{0, 1, 2, 3}, {0, 2, 1, 4}});
  EXPECT_EQ(mesh.count(Topo::Vertex), 5);
  EXPECT_EQ(mesh.count(Topo::Edge), 9);
  EXPECT_EQ(mesh.count(Topo::Triangle), 7);
  EXPECT_EQ(mesh.count(Topo::Tet), 2);
  Entity shared = mesh.down(tets[0], 0);
  EXPECT_EQ(mesh.down(tets[1], 0), shared);
  ASSERT_EQ(mesh.up(shared).size(), 2u);
  EXPECT_EQ(mesh.classification(shared), kR0);
  EXPECT_EQ(mesh.classification(mesh.down(tets[1], 1)), kF0);
  // The shared face keeps the orientation of the tet that made it.
  EXPECT_EQ(indices(mesh.vertices(shared)), (std::vector<int32_t>{0, 2, 1}));
  EXPECT_EQ(mesh.up(v[0]).size(), 4u);
  EXPECT_EQ(mesh.computeAdjacent(v[0], 3).size(), 2u);
  EXPECT_EQ(mesh.computeAdjacent(v[3], 3), (std::vector<Entity>{tets[0]}));
  EXPECT_EQ(mesh.entities(3), tets);
  EXPECT_TRUE(verify(mesh).ok()) << verify(mesh).summary();
}

TEST(Mesh, CreateFromDownEntities) {
  Mesh mesh;
  auto v = makeVertices(mesh, kTetPoints, kF0);
  Entity e01 = mesh.createEntity(Topo::Edge, kF0, std::array{v[0], v[1]});
  Entity e12 = mesh.createEntity(Topo::Edge, kF0, std::array{v[2], v[1]});  // reversed
  Entity e20 = mesh.createEntity(Topo::Edge, kF0, std::array{v[2], v[0]});
  EXPECT_EQ(indices(mesh.vertices(e12)), (std::vector<int32_t>{2, 1}));
  // The first edge's direction gives the orientation; the others chain in either direction.
  Entity t = mesh.createEntity(Topo::Triangle, kF0, std::array{e01, e12, e20});
  EXPECT_EQ(indices(mesh.vertices(t)), (std::vector<int32_t>{0, 1, 2}));
  EXPECT_EQ(mesh.up(e12).size(), 1u);
  // Edges that do not chain are refused, and nothing is created.
  Entity e03 = mesh.buildEntity(Topo::Edge, kF0, std::array{v[0], v[3]});
  EXPECT_THROW(mesh.createEntity(Topo::Triangle, kF0, std::array{e01, e03, e20}), Error);
  EXPECT_EQ(mesh.count(Topo::Triangle), 1);
  // Faces of the tet (0,1,2,3), in the local order of Topology.h with mixed orientations.
  Entity f1 = mesh.buildEntity(Topo::Triangle, kF0, std::array{v[0], v[1], v[3]});
  Entity f2 = mesh.buildEntity(Topo::Triangle, kF0, std::array{v[3], v[2], v[1]});
  Entity f3 = mesh.buildEntity(Topo::Triangle, kF0, std::array{v[2], v[0], v[3]});
  // The slots fix the order: with faces 1..3 = {0,2,3}, {2,1,3}, {1,0,3} the tet is
  // (0,2,1,3), whatever the stored orientation of face 0.
  Entity tet = mesh.createEntity(Topo::Tet, kR0, std::array{t, f3, f2, f1});
  EXPECT_EQ(indices(mesh.vertices(tet)), (std::vector<int32_t>{0, 2, 1, 3}));
  EXPECT_EQ(mesh.count(Topo::Edge), 6);
  // Faces that do not close a tet are refused, and so is a duplicate in any slot order.
  EXPECT_THROW(mesh.createEntity(Topo::Tet, kR0, std::array{t, f1, f1, f3}), Error);
  EXPECT_THROW(mesh.createEntity(Topo::Tet, kR0, std::array{t, f1, f2, f3}), Error);
  EXPECT_EQ(mesh.count(Topo::Tet), 1);
  // Orientation follows the first face, so this tet is inverted geometrically.
  VerifyReport report = verify(mesh);
  ASSERT_EQ(report.problems.size(), 1u) << report.summary();
  EXPECT_NE(report.summary().find("non-positive"), std::string::npos);
  mesh.destroy(tet);
  EXPECT_THROW(mesh.buildEntity(Topo::Triangle, kF0, std::array{v[1], v[0], v[2]}), Error)
      << "the same vertex set in another order is a duplicate";
  mesh.destroy(t);
  Entity t2 = mesh.buildEntity(Topo::Triangle, kF0, std::array{v[0], v[2], v[1]});
  EXPECT_EQ(t2.index, 0) << "the freed slot is reused";
  tet = mesh.createEntity(Topo::Tet, kR0, std::array{t2, f1, f2, f3});
  EXPECT_EQ(indices(mesh.vertices(tet)), (std::vector<int32_t>{0, 1, 2, 3}));
  EXPECT_EQ(tet.index, 0);
  EXPECT_TRUE(verify(mesh).ok()) << verify(mesh).summary();
}

TEST(Mesh, DestroyAndLifoReuse) {
  Mesh mesh;
  auto v = makeVertices(mesh, {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}, {0, 0, -1}}, kF0);
  auto tets = buildClosedTets(mesh, v, {{0, 1, 2, 3}, {0, 2, 1, 4}});
  Entity shared = mesh.down(tets[0], 0);
  EXPECT_THROW(mesh.destroy(shared), Error) << "a face with regions cannot be deleted";
  EXPECT_THROW(mesh.destroy(v[0]), Error);
  mesh.destroy(tets[0]);
  mesh.destroy(tets[1]);
  EXPECT_FALSE(mesh.alive(tets[0]));
  EXPECT_EQ(mesh.count(Topo::Tet), 0);
  EXPECT_EQ(mesh.capacity(Topo::Tet), 2);
  EXPECT_TRUE(mesh.up(shared).empty());
  EXPECT_THROW(mesh.destroy(tets[0]), Error);
  // LIFO: the last freed slot comes back first.
  Entity a = mesh.buildEntity(Topo::Tet, kR0, std::array{v[0], v[1], v[2], v[3]});
  Entity b = mesh.buildEntity(Topo::Tet, kR0, std::array{v[0], v[2], v[1], v[4]});
  EXPECT_EQ(a.index, 1);
  EXPECT_EQ(b.index, 0);
  EXPECT_EQ(mesh.count(Topo::Triangle), 7) << "faces were found, not recreated";
  EXPECT_EQ(mesh.capacity(Topo::Tet), 2);
  EXPECT_EQ(mesh.entities(3), (std::vector<Entity>{b, a}));
  // Deleting a whole tet's closure top-down empties the store.
  mesh.destroy(a);
  mesh.destroy(b);
  for (Entity f : mesh.entities(2)) mesh.destroy(f);
  for (Entity e : mesh.entities(1)) mesh.destroy(e);
  for (Entity x : mesh.entities(0)) mesh.destroy(x);
  EXPECT_EQ(mesh.countDim(0) + mesh.countDim(1) + mesh.countDim(2) + mesh.countDim(3), 0);
  EXPECT_EQ(mesh.computeDiagonal(), 0.0);
  Entity again = mesh.createVertex(Vec3(1, 2, 3), kR0);
  EXPECT_EQ(again.index, 4) << "vertex 4 was freed last";
  EXPECT_EQ(mesh.point(again), Vec3(1, 2, 3));
  EXPECT_TRUE(verify(mesh).ok()) << verify(mesh).summary();
}

TEST(Mesh, QuadPrismPyramid) {
  Mesh mesh;
  // A prism (0,1,2 | 3,4,5) with a pyramid on its quad face (1,2,5,4), apex 6.
  auto v = makeVertices(mesh,
                        {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}, {1, 0, 1}, {0, 1, 1},
                         {1, 1, 0.5}},
                        kF0);
  Entity prism = mesh.buildEntity(Topo::Prism, kR0, std::array{v[0], v[1], v[2], v[3], v[4], v[5]});
  EXPECT_EQ(mesh.count(Topo::Edge), 9);
  EXPECT_EQ(mesh.count(Topo::Triangle), 2);
  EXPECT_EQ(mesh.count(Topo::Quad), 3);
  EXPECT_EQ(mesh.down(prism, 0).topo, Topo::Triangle);
  EXPECT_EQ(mesh.down(prism, 2).topo, Topo::Quad);
  Entity quad = mesh.down(prism, 2);
  EXPECT_EQ(indices(mesh.vertices(quad)), (std::vector<int32_t>{1, 2, 5, 4}));
  EXPECT_EQ(mesh.downs(quad).size(), 4);
  // Pyramid base (0,1,2,3) = prism vertices (1,4,5,2): its face 0 (0,3,2,1) is the quad
  // (1,2,5,4) seen from the other side.
  Entity pyr = mesh.buildEntity(Topo::Pyramid, kR0, std::array{v[4], v[1], v[2], v[5], v[6]});
  EXPECT_EQ(mesh.down(pyr, 0), quad);
  EXPECT_EQ(mesh.up(quad).size(), 2u);
  EXPECT_EQ(mesh.count(Topo::Quad), 3);
  EXPECT_EQ(mesh.count(Topo::Triangle), 6);
  EXPECT_EQ(mesh.count(Topo::Edge), 13);
  Entity any[5] = {v[6], v[5], v[4], v[2], v[1]};
  EXPECT_EQ(mesh.findEntity(Topo::Pyramid, any), pyr);
  Entity six[6] = {v[5], v[4], v[3], v[2], v[1], v[0]};
  EXPECT_EQ(mesh.findEntity(Topo::Prism, six), prism);
  Entity q4[4] = {v[4], v[2], v[1], v[5]};
  EXPECT_EQ(mesh.findEntity(Topo::Quad, q4), quad);
  EXPECT_EQ(mesh.computeAdjacent(v[1], 3), (std::vector<Entity>{prism, pyr}));
  for (Entity f : mesh.entities(2)) {
    if (mesh.up(f).size() != 1) continue;
    mesh.reclassify(f, kF0);
    for (Entity e : mesh.downs(f)) mesh.reclassify(e, kF0);
  }
  EXPECT_TRUE(verify(mesh).ok()) << verify(mesh).summary();
  // Recreating both from their faces gives them back as they were, even the pyramid whose
  // base quad was stored by the prism in the other orientation.
  EntityList pf = mesh.downs(prism), yf = mesh.downs(pyr);
  mesh.destroy(prism);
  mesh.destroy(pyr);
  Entity prism2 = mesh.createEntity(Topo::Prism, kR0, std::span(pf.begin(), pf.end()));
  Entity pyr2 = mesh.createEntity(Topo::Pyramid, kR0, std::span(yf.begin(), yf.end()));
  EXPECT_EQ(indices(mesh.vertices(prism2)), (std::vector<int32_t>{0, 1, 2, 3, 4, 5}));
  EXPECT_EQ(indices(mesh.vertices(pyr2)), (std::vector<int32_t>{4, 1, 2, 5, 6}));
  // A pyramid whose apex is below its base is inverted.
  mesh.setPoint(v[6], Vec3(0.4, 0.4, 0.5), Vec2::Zero());
  VerifyReport report = verify(mesh);
  ASSERT_EQ(report.problems.size(), 1u) << report.summary();
  EXPECT_NE(report.problems[0].find("pyramid"), std::string::npos) << report.summary();
  mesh.setPoint(v[6], Vec3(1, 1, 0.5), Vec2::Zero());
  EXPECT_EQ(mesh.count(Topo::Pyramid), 1);
  EXPECT_EQ(mesh.count(Topo::Quad), 3);
  EXPECT_TRUE(verify(mesh).ok()) << verify(mesh).summary();
}

TEST(Mesh, ParametersAndMoves) {
  Mesh mesh;
  Entity a = mesh.createVertex(Vec3(1, 0, 0), kE0, Vec2(0.25, 0));
  EXPECT_EQ(mesh.param(a), Vec2(0.25, 0));
  EXPECT_EQ(mesh.classification(a), kE0);
  mesh.setPoint(a, Vec3(2, 0, 0), Vec2(0.5, 0));
  EXPECT_EQ(mesh.point(a), Vec3(2, 0, 0));
  EXPECT_EQ(mesh.param(a), Vec2(0.5, 0));
  EXPECT_THROW(mesh.createVertex(Vec3::Zero(), EntityId{}), Error);
  Entity b = mesh.createVertex(Vec3(0, 0, 0), kE0);
  EXPECT_THROW(mesh.buildEntity(Topo::Edge, EntityId{0, 0}, std::array{a, b}), Error)
      << "an edge cannot be classified on a model vertex";
  EXPECT_THROW(mesh.buildEntity(Topo::Edge, kE0, std::array{a, a}), Error);
  EXPECT_EQ(mesh.count(Topo::Edge), 0);
}

TEST(Quality, MaxDihedralAngleIsTheLargestOfTheSix) {
  const Vec3 pts[][4] = {
      {Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0, 1, 0), Vec3(0, 0, 1)},
      {Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0, 1, 0), Vec3(1, 1, 0.01)},   // sliver
      {Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0.5, 1, 0), Vec3(0.5, 0.3, 1e-4)},  // cap
      {Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(1, 0, 0), Vec3(0, 0, 1)}};    // an edge of length 0
  for (const auto& p : pts) {
    double angles[6];
    tetDihedralAngles(p[0], p[1], p[2], p[3], angles);
    EXPECT_DOUBLE_EQ(tetMaxDihedralAngle(p[0], p[1], p[2], p[3]),
                     *std::max_element(angles, angles + 6));
  }
}

// The sliver test's two arc cosines give exactly the smallest and largest of the six (the
// same bits: arc cosine is monotone), degenerate tets included (tetDihedralAngles gives 0
// at a degenerate edge, so the smallest is 0 there).
TEST(Quality, DihedralRangeIsExactlyTheSmallestAndLargestOfTheSix) {
  const Vec3 pts[][4] = {
      {Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0, 1, 0), Vec3(0, 0, 1)},
      {Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0, 1, 0), Vec3(1, 1, 0.01)},        // sliver
      {Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0.5, 1, 0), Vec3(0.5, 0.3, 1e-4)},  // cap
      {Vec3(0, 0, 0), Vec3(1e-3, 0, 0), Vec3(0, 2, 0), Vec3(0.3, 0.4, 5)},    // needle
      {Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(1, 0, 0), Vec3(0, 0, 1)}};          // an edge of length 0
  for (const auto& p : pts) {
    double angles[6];
    tetDihedralAngles(p[0], p[1], p[2], p[3], angles);
    const DihedralRange r = tetDihedralRange(p[0], p[1], p[2], p[3]);
    EXPECT_EQ(r.minDeg, *std::min_element(angles, angles + 6));
    EXPECT_EQ(r.maxDeg, *std::max_element(angles, angles + 6));
  }
}

TEST(Quality, RegularAndDegenerateTets) {
  const Vec3 a(1, 1, 1), b(1, -1, -1), c(-1, -1, 1), d(-1, 1, -1);
  ASSERT_GT(orient3d(a, b, c, d), 0.0);
  EXPECT_NEAR(tetQuality(a, b, c, d), 1.0, 1e-12);
  EXPECT_NEAR(tetAspectRatio(a, b, c, d), 1.0, 1e-12);
  double angles[6];
  tetDihedralAngles(a, b, c, d, angles);
  for (double x : angles) EXPECT_NEAR(x, std::acos(1.0 / 3.0) * 180 / M_PI, 1e-9);
  EXPECT_NEAR(tetQuality(a, c, b, d), -1.0, 1e-12);
  EXPECT_LE(tetQuality(Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0, 1, 0), Vec3(1, 1, 0)), 0.0);
  EXPECT_TRUE(std::isinf(tetAspectRatio(Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0, 1, 0), Vec3(1, 1, 0))));
  // The corner tet: right angles at the three edges through the origin.
  tetDihedralAngles(Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0, 1, 0), Vec3(0, 0, 1), angles);
  EXPECT_NEAR(angles[0], 90.0, 1e-9);   // edge (0,1)
  EXPECT_NEAR(angles[2], 90.0, 1e-9);   // edge (2,0)
  EXPECT_NEAR(angles[3], 90.0, 1e-9);   // edge (0,3)
  EXPECT_NEAR(angles[1], std::acos(1 / std::sqrt(3.0)) * 180 / M_PI, 1e-9);  // z=0, x+y+z=1
  const double q = tetQuality(Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0, 1, 0), Vec3(0, 0, 1));
  EXPECT_GT(q, 0.5);
  EXPECT_LT(q, 1.0);
  EXPECT_GT(tetAspectRatio(Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0, 1, 0), Vec3(0, 0, 1)), 1.0);
  // A sliver: four nearly coplanar points have a small quality and a huge aspect ratio.
  const double sliver = tetQuality(Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0, 1, 0), Vec3(1, 1, 0.01));
  EXPECT_GT(sliver, 0.0);
  EXPECT_LT(sliver, 0.1);
  EXPECT_EQ(triangleNormal(Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0, 1, 0)), Vec3(0, 0, 1));
  EXPECT_EQ(triangleNormal(Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(2, 0, 0)), Vec3::Zero());
}

TEST(UpListPool, ListsGrowThroughTheCapacitiesAndFreedBlocksComeBack) {
  UpListPool pool;
  // Enough handles for several slabs (the first is 2^18 handles): each list's contents
  // must survive the others' growth.
  std::vector<UpList> lists(30000);
  for (uint32_t k = 0; k < 40; ++k)
    for (size_t i = 0; i < lists.size(); ++i) lists[i].push_back(uint32_t(i * 100 + k), pool);
  for (size_t i = 0; i < lists.size(); ++i) {
    ASSERT_EQ(lists[i].size(), 40u);
    for (uint32_t k = 0; k < 40; ++k) ASSERT_EQ(lists[i].data()[k], uint32_t(i * 100 + k)) << i;
  }
  EXPECT_GT(pool.bytes(), size_t(30000) * 40 * 4) << "a list of 40 holds a block of 62";
  EXPECT_TRUE(lists[7].erase(7 * 100 + 3));
  EXPECT_EQ(lists[7].size(), 39u);
  EXPECT_EQ(lists[7].data()[3], 7u * 100 + 4) << "erase keeps the others' order";
  EXPECT_FALSE(lists[7].erase(3));
  // Released and grown again the same way, the lists take the freed blocks: no new slab.
  const size_t held = pool.bytes();
  for (UpList& list : lists) list.release(pool);
  EXPECT_TRUE(lists[0].empty());
  for (uint32_t k = 0; k < 40; ++k)
    for (UpList& list : lists) list.push_back(k, pool);
  EXPECT_EQ(pool.bytes(), held);
  for (const UpList& list : lists) ASSERT_EQ(list.data()[39], 39u);
  // Moved, a pool keeps its blocks where they are.
  UpListPool moved(std::move(pool));
  EXPECT_EQ(moved.bytes(), held);
  EXPECT_EQ(pool.bytes(), 0u);
  lists[0].push_back(40, moved);
  EXPECT_EQ(lists[0].data()[40], 40u);
}

TEST(Mesh, ACopyHasItsOwnUpwardLists) {
  // Eight tets around the z axis: the axis edge has eight faces and its ends twelve edges,
  // lists on the heap, which copies must not share.
  Mesh mesh;
  std::vector<Vec3> points{{0, 0, 0}, {0, 0, 1}};
  for (int i = 0; i < 8; ++i) points.push_back({std::cos(i * M_PI / 4), std::sin(i * M_PI / 4), 0.5});
  auto v = makeVertices(mesh, points, kR0);
  std::vector<std::array<int, 4>> fan;
  for (int i = 0; i < 8; ++i) fan.push_back({0, 1, 2 + i, 2 + (i + 1) % 8});
  for (auto& t : fan)
    if (orient3d(points[size_t(t[0])], points[size_t(t[1])], points[size_t(t[2])], points[size_t(t[3])]) < 0)
      std::swap(t[2], t[3]);
  auto tets = buildClosedTets(mesh, v, fan);
  const Entity axis = mesh.findEdge(v[0], v[1]);
  ASSERT_EQ(mesh.up(axis).size(), 8u);
  const Snapshot before = snapshot(mesh);
  Mesh copy = mesh;
  EXPECT_EQ(snapshot(copy), before);
  Mesh assigned;
  assigned.createVertex(Vec3(5, 5, 5), kR0);
  assigned = mesh;
  EXPECT_EQ(snapshot(assigned), before);
  // Emptying the copies leaves the original as it was, and growing it leaves them empty.
  for (Mesh* m : {&copy, &assigned}) {
    for (Entity t : tets) m->destroy(t);
    for (Entity f : m->entities(2)) m->destroy(f);
    for (Entity e : m->entities(1)) m->destroy(e);
    EXPECT_TRUE(m->up(v[0]).empty());
  }
  EXPECT_EQ(snapshot(mesh), before);
  EXPECT_TRUE(verify(mesh).ok()) << verify(mesh).summary();
  const size_t edgesAtV0 = mesh.up(v[0]).size();
  EXPECT_EQ(edgesAtV0, 9u) << "the axis and the eight fan edges";
  for (int i = 0; i < 6; ++i)
    mesh.buildEntity(Topo::Edge, kR0, std::array{v[0], mesh.createVertex(Vec3(i, 0, -1), kR0)});
  EXPECT_EQ(mesh.up(v[0]).size(), edgesAtV0 + 6);
  EXPECT_TRUE(copy.up(v[0]).empty());
  EXPECT_TRUE(assigned.up(v[0]).empty());
  // A moved-from mesh's pool is empty, not shared.
  Mesh moved = std::move(copy);
  EXPECT_EQ(moved.count(Topo::Tet), 0);
  EXPECT_EQ(moved.count(Topo::Vertex), 10);
}

TEST(VertexKeyTable, FindsEachKeyByItsVerticesAndNothingElse) {
  // Keys around vertex 2 (several in its row), one with a repeated key, one vertex unused.
  const std::vector<std::array<int32_t, 3>> keys{{2, 5, 7}, {0, 1, 2}, {2, 3, 5}, {2, 5, 6}, {2, 3, 5}, {4, 5, 7}};
  const std::vector<int> values{10, 11, 12, 13, 14, 15};
  const VertexKeyTable<3, int> table(keys, values, 8);
  for (size_t i = 0; i < keys.size(); ++i) {
    const int* found = table.find(keys[i]);
    ASSERT_NE(found, nullptr) << i;
    EXPECT_EQ(*found, i == 4 ? 12 : values[i]) << "a repeated key gives its first value";
  }
  for (const std::array<int32_t, 3>& absent : std::vector<std::array<int32_t, 3>>{
           {2, 5, 8}, {2, 6, 7}, {3, 5, 7}, {1, 2, 3}, {7, 8, 9}, {9, 10, 11}, {-1, 2, 3}})
    EXPECT_EQ(table.find(absent), nullptr) << absent[0] << " " << absent[1] << " " << absent[2];
  const std::vector<std::array<int32_t, 2>> edges{{0, 3}, {3, 4}};
  const std::vector<char> marks{'a', 'b'};
  const VertexKeyTable<2, char> edgeTable(edges, marks, 5);
  EXPECT_EQ(*edgeTable.find({3, 4}), 'b');
  EXPECT_EQ(edgeTable.find({0, 4}), nullptr);
  EXPECT_THROW((VertexKeyTable<2, char>(edges, marks, 4)), Error) << "vertex 4 is beyond the table's 4";
}
