// Mesh::buildTets gives exactly the mesh that buildEntity on each tet in turn gives, into a
// mesh with no free slot or with one to reuse.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <string>
#include <vector>

#include "common/Error.h"
#include "common/Parallel.h"
#include "driver/Pipeline.h"
#include "mesh/Mesh.h"
#include "mesh/Verify.h"
#include "model/Construct.h"

using namespace galm;
using mesh::Entity;
using mesh::Topo;

namespace {

// Every stored fact of both meshes, topology by topology and slot by slot.
void expectSameMesh(const mesh::Mesh& a, const mesh::Mesh& b) {
  for (int t = 0; t < mesh::kTopoCount; ++t) {
    const Topo topo = Topo(t);
    ASSERT_EQ(a.capacity(topo), b.capacity(topo)) << mesh::nameOf(topo);
    for (int32_t i = 0; i < a.capacity(topo); ++i) {
      const Entity e{topo, i};
      ASSERT_EQ(a.alive(e), b.alive(e));
      if (!a.alive(e)) continue;
      ASSERT_EQ(a.classification(e), b.classification(e)) << mesh::nameOf(topo) << " " << i;
      const auto va = a.vertices(e), vb = b.vertices(e);
      ASSERT_TRUE(std::equal(va.begin(), va.end(), vb.begin(), vb.end())) << mesh::nameOf(topo) << " " << i;
      const auto da = a.downs(e), db = b.downs(e);
      ASSERT_TRUE(std::equal(da.begin(), da.end(), db.begin(), db.end())) << mesh::nameOf(topo) << " " << i;
      const auto ua = a.up(e), ub = b.up(e);
      ASSERT_TRUE(std::equal(ua.begin(), ua.end(), ub.begin(), ub.end())) << mesh::nameOf(topo) << " " << i;
    }
  }
}

struct Rebuild {
  mesh::Mesh surface;  // the vertices and boundary triangles of a meshed model
  std::vector<std::array<Entity, 4>> tets;
  std::vector<EntityId> on;
};

// The two boxes meshed by the pipeline, taken apart: its vertices and boundary triangles
// in a new mesh, its tets as vertex lists in an order that shares faces and edges in
// every way (half of them reversed, so that faces are met from both sides first).
Rebuild twoBoxesApart() {
  model::Model two = model::makeTwoBoxes();
  driver::PipelineOptions opt;
  opt.surface.size = 0.05;
  const driver::PipelineResult r = driver::runPipeline(two, opt);
  Rebuild out;
  std::vector<Entity> vertexOf(size_t(r.mesh.capacity(Topo::Vertex)));
  for (Entity v : r.mesh.entities(0))
    vertexOf[size_t(v.index)] = out.surface.createVertex(r.mesh.point(v), r.mesh.classification(v), r.mesh.param(v));
  for (Entity f : r.mesh.entities(2)) {
    if (r.mesh.classification(f).dim != 2) continue;
    const auto v = r.mesh.vertices(f);
    const Entity tri[3] = {vertexOf[size_t(v[0].index)], vertexOf[size_t(v[1].index)], vertexOf[size_t(v[2].index)]};
    out.surface.buildEntity(Topo::Triangle, r.mesh.classification(f), tri);
  }
  // Edges on model edges keep their classification (buildEntity gave them the face's).
  for (Entity e : r.mesh.entities(1)) {
    if (r.mesh.classification(e).dim != 1) continue;
    const auto v = r.mesh.vertices(e);
    out.surface.reclassify(out.surface.findEdge(vertexOf[size_t(v[0].index)], vertexOf[size_t(v[1].index)]),
                           r.mesh.classification(e));
  }
  std::vector<Entity> cells = r.mesh.entities(3);
  std::reverse(cells.begin() + cells.size() / 2, cells.end());
  for (Entity t : cells) {
    const auto v = r.mesh.vertices(t);
    out.tets.push_back({vertexOf[size_t(v[0].index)], vertexOf[size_t(v[1].index)], vertexOf[size_t(v[2].index)],
                        vertexOf[size_t(v[3].index)]});
    out.on.push_back(r.mesh.classification(t));
  }
  return out;
}

}  // namespace

TEST(BulkBuild, BuildTetsMakesTheMeshBuildEntityMakesWhateverTheThreadCount) {
  const Rebuild parts = twoBoxesApart();
  // Enough tets that the face sort runs in several chunks and merges (common/Parallel.h).
  ASSERT_GT(parts.tets.size(), 20000u);
  mesh::Mesh oneByOne = parts.surface;
  for (size_t t = 0; t < parts.tets.size(); ++t) oneByOne.buildEntity(Topo::Tet, parts.on[t], parts.tets[t]);
  ASSERT_TRUE(mesh::verify(oneByOne).ok()) << mesh::verify(oneByOne).summary();
  for (int threads : {1, 2, 4}) {
    SCOPED_TRACE(std::to_string(threads) + " threads");
    setThreadCount(threads);
    mesh::Mesh bulk = parts.surface;
    // In two calls: the second sees the first's faces and edges, as buildEntity would.
    const size_t half = parts.tets.size() / 2;
    const std::vector<Entity> a = bulk.buildTets(std::span(parts.tets).first(half), std::span(parts.on).first(half));
    const std::vector<Entity> b = bulk.buildTets(std::span(parts.tets).subspan(half), std::span(parts.on).subspan(half));
    EXPECT_EQ(a.size() + b.size(), parts.tets.size());
    expectSameMesh(oneByOne, bulk);
  }
  setThreadCount(0);
}

// Batches of any size give the same mesh: one tet a batch, a few, the default, and all
// at once (as the volume fill builds TetGen's tets).
TEST(BulkBuild, AnyBatchSizeGivesTheMeshBuildEntityMakes) {
  const Rebuild parts = twoBoxesApart();
  mesh::Mesh oneByOne = parts.surface;
  for (size_t t = 0; t < parts.tets.size(); ++t) oneByOne.buildEntity(Topo::Tet, parts.on[t], parts.tets[t]);
  for (size_t batch : {size_t(1), size_t(7), size_t(1000), mesh::Mesh::kBuildBatch, parts.tets.size()}) {
    SCOPED_TRACE("batch " + std::to_string(batch));
    mesh::Mesh bulk = parts.surface;
    const std::vector<Entity> made = bulk.buildTets(parts.tets, parts.on, batch);
    EXPECT_EQ(made.size(), parts.tets.size());
    expectSameMesh(oneByOne, bulk);
  }
  mesh::Mesh bulk = parts.surface;
  EXPECT_THROW(bulk.buildTets(parts.tets, parts.on, 0), Error);
}

// With the mesh's triangles that the tets share given (a fill's cavity boundary), faces and
// edges are matched among them instead of searched for: the same mesh, in any batch size.
// A shared triangle left out is made again, which verify() reports.
TEST(BulkBuild, SharedTrianglesGiveTheMeshBuildEntityMakes) {
  const Rebuild parts = twoBoxesApart();
  mesh::Mesh oneByOne = parts.surface;
  for (size_t t = 0; t < parts.tets.size(); ++t) oneByOne.buildEntity(Topo::Tet, parts.on[t], parts.tets[t]);
  const std::vector<Entity> boundary = parts.surface.entities(2);
  ASSERT_GT(boundary.size(), 100u);
  for (size_t batch : {size_t(7), mesh::Mesh::kBuildBatch, parts.tets.size()}) {
    SCOPED_TRACE("batch " + std::to_string(batch));
    mesh::Mesh bulk = parts.surface;
    bulk.buildTets(parts.tets, parts.on, batch, boundary);
    expectSameMesh(oneByOne, bulk);
  }
  mesh::Mesh missing = parts.surface;
  missing.buildTets(parts.tets, parts.on, mesh::Mesh::kBuildBatch, std::span(boundary).subspan(1));
  EXPECT_FALSE(mesh::verify(missing).ok()) << "a boundary triangle made twice should be reported";
  mesh::Mesh wrong = parts.surface;
  const std::vector<Entity> notTriangles = parts.surface.entities(1);
  EXPECT_THROW(wrong.buildTets(parts.tets, parts.on, mesh::Mesh::kBuildBatch, notTriangles), Error);
}

// A store with a free slot (an entity destroyed) has it reused first, as buildEntity
// reuses it.
TEST(BulkBuild, AFreeSlotIsReusedAsBuildEntityReusesIt) {
  const Rebuild parts = twoBoxesApart();
  mesh::Mesh withHole = parts.surface;
  // An edge between two vertices that share none, made and destroyed: its slot is free.
  const std::vector<Entity> vs = withHole.entities(0);
  Entity far;
  for (Entity v : vs)
    if (!withHole.findEdge(vs[0], v).valid() && v != vs[0]) far = v;
  ASSERT_TRUE(far.valid());
  const Entity hole = withHole.buildEntity(Topo::Edge, EntityId{3, 0}, std::array{vs[0], far});
  withHole.destroy(hole);
  mesh::Mesh oneByOne = withHole;
  for (size_t t = 0; t < parts.tets.size(); ++t) oneByOne.buildEntity(Topo::Tet, parts.on[t], parts.tets[t]);
  mesh::Mesh bulk = withHole;
  bulk.buildTets(parts.tets, parts.on);
  expectSameMesh(oneByOne, bulk);
  EXPECT_TRUE(bulk.alive(Entity{Topo::Edge, hole.index})) << "the free slot is used again";
}

TEST(BulkBuild, ATetTwiceIsRefusedAsBuildEntityRefusesIt) {
  mesh::Mesh m;
  std::array<Entity, 4> v;
  const Vec3 p[4] = {Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0, 1, 0), Vec3(0, 0, 1)};
  for (int i = 0; i < 4; ++i) v[size_t(i)] = m.createVertex(p[i], EntityId{3, 0});
  const std::vector<std::array<Entity, 4>> twice = {v, {v[1], v[2], v[0], v[3]}};
  const std::vector<EntityId> on(2, EntityId{3, 0});
  EXPECT_THROW(m.buildTets(twice, on), Error);
  mesh::Mesh fresh;
  for (int i = 0; i < 4; ++i) fresh.createVertex(p[i], EntityId{3, 0});
  const std::vector<std::array<Entity, 4>> repeated = {{v[0], v[1], v[1], v[3]}};
  EXPECT_THROW(fresh.buildTets(repeated, std::vector<EntityId>{EntityId{3, 0}}), Error);
}

namespace {

// A strip of tets, each sharing a face with the one before (tet i has vertices i .. i + 3),
// long enough to cross buildTets' batches: faces and edges made by one batch are found by
// the next.
struct Strip {
  mesh::Mesh vertices;
  std::vector<std::array<Entity, 4>> tets;
  std::vector<EntityId> on;
};

Strip stripOf(int tetCount) {
  Strip s;
  std::vector<Entity> v;
  for (int i = 0; i < tetCount + 3; ++i)  // on a helix, so that no four are coplanar
    v.push_back(s.vertices.createVertex(Vec3(std::cos(0.7 * i), std::sin(0.7 * i), 0.05 * i), EntityId{3, 0}));
  for (int i = 0; i < tetCount; ++i) {
    s.tets.push_back({v[size_t(i)], v[size_t(i + 1)], v[size_t(i + 2)], v[size_t(i + 3)]});
    s.on.push_back(EntityId{3, 0});
  }
  return s;
}

// More tets than one batch of buildTets takes (2^16).
constexpr int kPastOneBatch = 70000;

}  // namespace

TEST(BulkBuild, TetsAcrossBatchesShareFacesAndEdgesAsBuildEntityMakesThem) {
  const Strip s = stripOf(kPastOneBatch);
  mesh::Mesh oneByOne = s.vertices;
  for (size_t t = 0; t < s.tets.size(); ++t) oneByOne.buildEntity(Topo::Tet, s.on[t], s.tets[t]);
  mesh::Mesh bulk = s.vertices;
  bulk.buildTets(s.tets, s.on);
  expectSameMesh(oneByOne, bulk);
  // The first tet has 4 faces and 6 edges; each next one brings one new vertex, with its
  // three edges to the shared face and three new faces.
  EXPECT_EQ(bulk.count(Topo::Triangle), 4 + 3 * (kPastOneBatch - 1));
  EXPECT_EQ(bulk.count(Topo::Edge), 6 + 3 * (kPastOneBatch - 1));
}

TEST(BulkBuild, ATetRepeatedInALaterBatchIsRefused) {
  Strip s = stripOf(kPastOneBatch);
  const std::array<Entity, 4> first = s.tets[0];
  s.tets.push_back({first[2], first[0], first[1], first[3]});
  s.on.push_back(EntityId{3, 0});
  mesh::Mesh bulk = s.vertices;
  EXPECT_THROW(bulk.buildTets(s.tets, s.on), Error);
}

// On two threads a batch's faces are grouped while the batch before it fills its upward
// lists: a tet that repeats a vertex in a later batch is still refused, with the message
// of the check, and the batches before it are built whole (a strip is no closed mesh, so
// verify() does not apply).
TEST(BulkBuild, ABadTetInALaterBatchIsRefusedWhileTheBatchBeforeIsLinked) {
  Strip s = stripOf(50);
  s.tets[37] = {s.tets[37][0], s.tets[37][1], s.tets[37][1], s.tets[37][3]};
  for (int threads : {1, 2}) {
    SCOPED_TRACE(std::to_string(threads) + " threads");
    setThreadCount(threads);
    mesh::Mesh bulk = s.vertices;
    try {
      bulk.buildTets(s.tets, s.on, 7);
      ADD_FAILURE() << "not refused";
    } catch (const Error& e) {
      EXPECT_NE(std::string(e.what()).find("repeats a vertex"), std::string::npos) << e.what();
    }
    EXPECT_EQ(bulk.count(Topo::Tet), 35) << "the five batches before the bad one";
    // Their faces each list their tets: the fifth batch was linked, not cut short.
    for (const Entity t : bulk.entities(3))
      for (const Entity f : bulk.downs(t)) {
        const auto up = bulk.up(f);
        EXPECT_NE(std::find(up.begin(), up.end(), t), up.end());
      }
  }
  setThreadCount(0);
}
