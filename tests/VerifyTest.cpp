// verify(): true on valid meshes, and each kind of problem reported on a broken one.
#include <gtest/gtest.h>

#include "mesh/Mesh.h"
#include "mesh/Verify.h"
#include "MeshTestUtil.h"

using namespace galm;
using namespace galm::mesh;
using namespace galm::mesh::test;

namespace {

bool reports(const VerifyReport& r, const std::string& what) {
  return r.summary().find(what) != std::string::npos;
}

}  // namespace

TEST(Verify, EmptyAndValidMeshes) {
  Mesh empty;
  EXPECT_TRUE(verify(empty).ok());
  EXPECT_EQ(verify(empty).summary(), "");
  Mesh mesh;
  auto v = makeVertices(mesh, {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}, {0, 0, -1}}, kF0);
  buildClosedTets(mesh, v, {{0, 1, 2, 3}, {0, 2, 1, 4}});
  EXPECT_TRUE(verify(mesh).ok()) << verify(mesh).summary();
}

TEST(Verify, InvertedTet) {
  Mesh mesh;
  auto v = makeVertices(mesh, {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}}, kF0);
  buildClosedTets(mesh, v, {{0, 2, 1, 3}});
  VerifyReport r = verify(mesh);
  ASSERT_EQ(r.problems.size(), 1u) << r.summary();
  EXPECT_TRUE(reports(r, "tet 0 (0 2 1 3): non-positive volume")) << r.summary();
  EXPECT_TRUE(verify(mesh, {.checkGeometry = false}).ok());
  // A flat tet is as invalid as an inverted one.
  Mesh flat;
  auto w = makeVertices(flat, {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {1, 1, 0}}, kF0);
  buildClosedTets(flat, w, {{0, 1, 2, 3}});
  EXPECT_TRUE(reports(verify(flat), "non-positive")) << verify(flat).summary();
  // Rebuilding the tet positively repairs the first mesh.
  mesh.destroy(mesh.entities(3)[0]);
  mesh.buildEntity(Topo::Tet, kR0, std::array{v[0], v[1], v[2], v[3]});
  EXPECT_TRUE(verify(mesh).ok()) << verify(mesh).summary();
}

// Two positive tets on the same side of their shared face overlap: verify says so, and
// the two on its two sides pass.
TEST(Verify, RegionsOnTheSameSideOfAFaceOverlap) {
  Mesh mesh;
  auto v = makeVertices(mesh, {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}, {0.2, 0.2, 0.5}, {0, 0, -1}}, kF0);
  buildClosedTets(mesh, v, {{0, 1, 2, 3}, {0, 1, 2, 4}});
  EXPECT_TRUE(reports(verify(mesh), "same side of it (they overlap)")) << verify(mesh).summary();
  Mesh apart;
  auto w = makeVertices(apart, {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}, {0, 0, -1}}, kF0);
  buildClosedTets(apart, w, {{0, 1, 2, 3}, {0, 2, 1, 4}});
  EXPECT_TRUE(verify(apart).ok()) << verify(apart).summary();
}

TEST(Verify, FaceWithThreeRegions) {
  Mesh mesh;
  auto v = makeVertices(mesh,
                        {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}, {0, 0, -1}, {0.2, 0.2, 2}},
                        kF0);
  auto tets = buildClosedTets(mesh, v, {{0, 1, 2, 3}, {0, 2, 1, 4}});
  ASSERT_TRUE(verify(mesh).ok()) << verify(mesh).summary();
  mesh.buildEntity(Topo::Tet, kR0, std::array{v[0], v[1], v[2], v[5]});
  VerifyReport r = verify(mesh);
  EXPECT_TRUE(reports(r, "3 regions (at most 2)")) << r.summary();
  // The new tet's faces are inside the region with one tet each: Def. 3.9 is violated too.
  EXPECT_TRUE(reports(r, "regions (must be 2)")) << r.summary();
  mesh.destroy(mesh.entities(3)[2]);
  for (Entity f : mesh.entities(2))
    if (mesh.up(f).empty()) mesh.destroy(f);
  for (Entity e : mesh.entities(1))
    if (mesh.up(e).empty()) mesh.destroy(e);
  EXPECT_EQ(mesh.count(Topo::Triangle), 7);
  EXPECT_TRUE(verify(mesh).ok()) << verify(mesh).summary();
}

TEST(Verify, Misclassification) {
  Mesh mesh;
  auto v = makeVertices(mesh, {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}, {0, 0, -1}}, kF0);
  auto tets = buildClosedTets(mesh, v, {{0, 1, 2, 3}, {0, 2, 1, 4}});
  Entity shared = mesh.down(tets[0], 0);
  // A face inside R0 bounding tets in R0 is said to be in R1.
  mesh.reclassify(shared, kR1);
  VerifyReport r = verify(mesh);
  EXPECT_TRUE(reports(r, "misclassified")) << r.summary();
  mesh.reclassify(shared, kR0);
  // A boundary edge put on another model face than its faces.
  Entity edge = mesh.findEdge(v[0], v[3]);
  mesh.reclassify(edge, kF1);
  r = verify(mesh);
  EXPECT_TRUE(reports(r, "misclassified")) << r.summary();
  EXPECT_TRUE(reports(r, "faces on that model face (must be 2)")) << r.summary();
  // An edge on a model vertex: dimension too low.
  mesh.reclassify(edge, EntityId{0, 4});
  r = verify(mesh);
  EXPECT_TRUE(reports(r, "of lower dimension")) << r.summary();
  mesh.reclassify(edge, kF0);
  // A vertex inside the region while its boundary edges are on F0.
  mesh.reclassify(v[3], kR0);
  EXPECT_TRUE(reports(verify(mesh), "misclassified"));
  mesh.reclassify(v[3], kE0);  // on a model edge is allowed below faces
  EXPECT_TRUE(verify(mesh).ok()) << verify(mesh).summary();
  mesh.reclassify(v[3], kF0);
  EXPECT_TRUE(verify(mesh).ok()) << verify(mesh).summary();
}

TEST(Verify, OpenRingInsideRegion) {
  // An edge inside the region must be closed by its tets: two tets around an interior edge
  // with their boundary faces said to be inside the region break Def. 3.9.
  Mesh mesh;
  auto v = makeVertices(mesh, {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}, {0, 0, -1}}, kF0);
  buildClosedTets(mesh, v, {{0, 1, 2, 3}, {0, 2, 1, 4}});
  Entity edge = mesh.findEdge(v[0], v[1]);
  mesh.reclassify(edge, kR0);
  for (Entity f : mesh.up(edge)) mesh.reclassify(f, kR0);
  VerifyReport r = verify(mesh);
  EXPECT_TRUE(reports(r, "not a closed ring")) << r.summary();
  EXPECT_TRUE(reports(r, "regions (must be 2)")) << r.summary();
  VerifyReport capped = verify(mesh, {.checkGeometry = true, .maxProblems = 1});
  EXPECT_EQ(capped.problems.size(), 1u);
  for (Entity f : mesh.up(edge))
    if (mesh.up(f).size() == 1) mesh.reclassify(f, kF0);
  mesh.reclassify(edge, kF0);
  EXPECT_TRUE(verify(mesh).ok()) << verify(mesh).summary();
}

TEST(Verify, SurfaceMesh) {
  // Two triangles on F0 bounded by model edges: a valid surface mesh; an open edge on F0 not.
  Mesh mesh;
  auto v = makeVertices(mesh, {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}}, kE0);
  mesh.buildEntity(Topo::Triangle, kF0, std::array{v[0], v[1], v[2]});
  mesh.buildEntity(Topo::Triangle, kF0, std::array{v[0], v[2], v[3]});
  VerifyReport r = verify(mesh);
  EXPECT_EQ(r.problems.size(), 4u) << r.summary();  // the four border edges have 1 face
  for (Entity e : mesh.entities(1))
    if (mesh.up(e).size() == 1) mesh.reclassify(e, kE0);
  EXPECT_TRUE(verify(mesh).ok()) << verify(mesh).summary();
}
