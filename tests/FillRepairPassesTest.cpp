// The fill's repair passes hand their lists of bad tets on (SliverOptions::candidates,
// VertexImprovementOptions::candidates, and what each pass reports it left and changed)
// instead of looking at every tet again: checked on TetGen's tets of a nudged lattice, full
// of slivers and folds, against the scans of every tet that the lists replace.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <iterator>
#include <vector>

#include <tetgen.h>

#include "common/Predicates.h"
#include "mesh/Mesh.h"
#include "volume/TetGenRun.h"
#include "volume/SliverRemoval.h"
#include "volume/VertexImprovement.h"

using namespace galm;
using mesh::Entity;
using mesh::Topo;

namespace {

// The Delaunay tets (TetGen, no quality switch) of a cubic lattice of points nudged by a
// little deterministic noise: the four corners of each lattice face are nearly cospherical
// and coplanar, so the lattice's cubes split into tets with slivers and folds among them.
// The tets of the first `fixedTets` indices stay, as layer tets do in the fill's repair.
struct Fill {
  mesh::Mesh m;
  int32_t fixedTets = 0;
  volume::SliverOptions slivers() const {
    volume::SliverOptions o;
    o.isFixed = [n = fixedTets](Entity t) { return t.index < n; };
    return o;
  }
  volume::VertexImprovementOptions vertices() const {
    volume::VertexImprovementOptions o;
    o.isFixed = [n = fixedTets](Entity t) { return t.index < n; };
    return o;
  }
};

Fill unrepairedFill(int side) {
  std::vector<double> xyz;
  for (int i = 0; i < side; ++i)
    for (int j = 0; j < side; ++j)
      for (int k = 0; k < side; ++k) {
        const int n = (i * side + j) * side + k;
        // Noise of a few thousandths of the spacing, from the point's index alone.
        auto nudge = [n](int axis) { return 0.004 * std::sin(12.9898 * n + 78.233 * axis); };
        xyz.insert(xyz.end(), {i + nudge(0), j + nudge(1), k + nudge(2)});
      }
  tetgenio in;
  in.numberofpoints = int(xyz.size() / 3);
  in.pointlist = new REAL[xyz.size()];
  std::copy(xyz.begin(), xyz.end(), in.pointlist);
  const volume::TetGenOutput out = volume::runTetGen("nQ", in);
  Fill f;
  std::vector<Entity> vertex;
  for (int p = 0; p < out.pointCount(); ++p)
    vertex.push_back(f.m.createVertex(Vec3(out.points[3 * size_t(p)], out.points[3 * size_t(p) + 1],
                                           out.points[3 * size_t(p) + 2]),
                                      EntityId{3, 0}));
  std::vector<std::array<Entity, 4>> tets;
  for (int t = 0; t < out.tetCount(); ++t) {
    std::array<Entity, 4> v;
    for (int j = 0; j < 4; ++j) v[size_t(j)] = vertex[size_t(out.tets[4 * size_t(t) + size_t(j)])];
    if (orient3d(f.m.point(v[0]), f.m.point(v[1]), f.m.point(v[2]), f.m.point(v[3])) < 0) std::swap(v[1], v[2]);
    tets.push_back(v);
  }
  f.m.buildTets(tets, std::vector<EntityId>(tets.size(), EntityId{3, 0}));
  // The hull is the model's boundary, as a fill's boundary is: its triangles, edges and
  // vertices on a model face, so that no repair changes or removes them.
  for (Entity t : f.m.entities(2)) {
    if (f.m.up(t).size() != 1) continue;
    f.m.reclassify(t, EntityId{2, 0});
    for (Entity e : f.m.downs(t)) f.m.reclassify(e, EntityId{2, 0});
    for (Entity v : f.m.vertices(t)) f.m.reclassify(v, EntityId{2, 0});
  }
  f.fixedTets = int32_t(tets.size() / 10);
  return f;
}

// The tets sliver removal would start from, found by a scan of every tet (no pass runs).
std::vector<Entity> sliversByScan(mesh::Mesh m, volume::SliverOptions o) {
  o.passes = 0;
  o.candidates = nullptr;
  return volume::removeSlivers(m, o).leftTets;
}

// The tets vertex improvement would start from, by a scan of every tet.
std::vector<Entity> foldsByScan(mesh::Mesh m, volume::VertexImprovementOptions o) {
  o.passes = 0;
  o.candidates = nullptr;
  return volume::improveByVertices(m, o).leftTets;
}

// Every tet (index, vertices) and every vertex position of both meshes.
void expectSameTets(const mesh::Mesh& a, const mesh::Mesh& b) {
  ASSERT_EQ(a.capacity(Topo::Tet), b.capacity(Topo::Tet));
  ASSERT_EQ(a.capacity(Topo::Vertex), b.capacity(Topo::Vertex));
  for (int32_t i = 0; i < a.capacity(Topo::Tet); ++i) {
    const Entity t{Topo::Tet, i};
    ASSERT_EQ(a.alive(t), b.alive(t)) << i;
    if (!a.alive(t)) continue;
    const auto va = a.vertices(t), vb = b.vertices(t);
    ASSERT_TRUE(std::equal(va.begin(), va.end(), vb.begin(), vb.end())) << i;
  }
  for (int32_t i = 0; i < a.capacity(Topo::Vertex); ++i) {
    const Entity v{Topo::Vertex, i};
    ASSERT_EQ(a.alive(v), b.alive(v)) << i;
    if (a.alive(v)) ASSERT_EQ(a.point(v), b.point(v)) << i;
  }
}

}  // namespace

TEST(FillRepairPasses, SliverRemovalFromCandidatesIsSliverRemovalFromAScan) {
  const Fill f = unrepairedFill(10);
  const mesh::Mesh& fill = f.m;
  const std::vector<Entity> bad = sliversByScan(fill, f.slivers());
  ASSERT_GT(bad.size(), 10u) << "the unrepaired fill should have slivers to remove";
  mesh::Mesh scanned = fill, fromBad = fill, fromAll = fill;
  const volume::SliverStats a = volume::removeSlivers(scanned, f.slivers());
  volume::SliverOptions o = f.slivers();
  o.candidates = &bad;
  const volume::SliverStats b = volume::removeSlivers(fromBad, o);
  const std::vector<Entity> all = fill.entities(3);
  o.candidates = &all;
  const volume::SliverStats c = volume::removeSlivers(fromAll, o);
  EXPECT_GT(a.swaps, 0);
  for (const volume::SliverStats* s : {&b, &c}) {
    EXPECT_EQ(s->slivers, a.slivers);
    EXPECT_EQ(s->swaps, a.swaps);
    EXPECT_EQ(s->left, a.left);
    EXPECT_EQ(s->leftTets, a.leftTets);
  }
  expectSameTets(scanned, fromBad);
  expectSameTets(scanned, fromAll);
  // What a pass reports it left is what a scan finds.
  EXPECT_EQ(a.leftTets, sliversByScan(scanned, f.slivers()));
  EXPECT_EQ(int(a.leftTets.size()), a.left);
}

TEST(FillRepairPasses, SliverRemovalSkippingKnownFailuresIsSliverRemovalRetryingThem) {
  // A tet that could not be improved is skipped until a reconnection near it stamps what
  // its improvement reads; retrying every one instead must give the same mesh, in more
  // attempts. Both obtuse weights the fill uses (the second pass weighs folds more).
  const Fill f = unrepairedFill(10);
  for (const double weight : {volume::SliverOptions().obtuseWeight, volume::kFoldWeight}) {
    mesh::Mesh skipping = f.m, retrying = f.m;
    volume::SliverOptions o = f.slivers();
    o.obtuseWeight = weight;
    const volume::SliverStats a = volume::removeSlivers(skipping, o);
    o.skipKnownFailures = false;
    const volume::SliverStats b = volume::removeSlivers(retrying, o);
    EXPECT_GT(a.swaps, 0);
    EXPECT_EQ(a.slivers, b.slivers);
    EXPECT_EQ(a.swaps, b.swaps);
    EXPECT_EQ(a.leftTets, b.leftTets);
    expectSameTets(skipping, retrying);
    EXPECT_LT(a.attempts, b.attempts) << "some failures should have been skipped (weight " << weight << ")";
  }
}

TEST(FillRepairPasses, VertexImprovementReportsWhatItLeftAndEveryTetItChanged) {
  // Straight from TetGen, with its folds: sliver removal would take most of them out.
  const Fill f = unrepairedFill(4);
  mesh::Mesh m = f.m;
  volume::SliverStats slivers;
  slivers.leftTets = sliversByScan(m, f.slivers());
  const mesh::Mesh before = m;
  // Folds (largest angle over the vertex bound) are slivers (over the sliver bound) too.
  ASSERT_GE(f.vertices().minLargeDihedralToFixDeg, f.slivers().minLargeDihedralToFixDeg);
  const std::vector<Entity> folds = foldsByScan(m, f.vertices());
  for (Entity t : folds) EXPECT_TRUE(std::binary_search(slivers.leftTets.begin(), slivers.leftTets.end(), t));

  volume::VertexImprovementOptions fromSlivers = f.vertices();
  fromSlivers.candidates = &slivers.leftTets;
  mesh::Mesh scanned = m;
  const volume::VertexImprovementStats a = volume::improveByVertices(scanned, f.vertices());
  const volume::VertexImprovementStats b = volume::improveByVertices(m, fromSlivers);
  EXPECT_EQ(b.bad, a.bad);
  EXPECT_EQ(b.moved, a.moved);
  EXPECT_EQ(b.inserted, a.inserted);
  EXPECT_EQ(b.leftTets, a.leftTets);
  expectSameTets(scanned, m);
  EXPECT_EQ(a.leftTets, foldsByScan(scanned, f.vertices()));
  ASSERT_FALSE(a.changedAll) << "no kept face split: the options have no closest-point query";

  // Every live tet that is new or moved is in `changed`, which is what lets the next
  // sliver pass start from its last list and these: that start is the scan's.
  for (Entity t : scanned.entities(3)) {
    bool same = before.alive(t);
    if (same) {
      const auto va = before.vertices(t), vb = scanned.vertices(t);
      same = std::equal(va.begin(), va.end(), vb.begin(), vb.end());
      for (Entity v : vb) same = same && before.point(v) == scanned.point(v);
    }
    if (!same) EXPECT_TRUE(std::binary_search(a.changed.begin(), a.changed.end(), t)) << t.index;
  }
  std::vector<Entity> candidates;
  std::merge(slivers.leftTets.begin(), slivers.leftTets.end(), a.changed.begin(), a.changed.end(),
             std::back_inserter(candidates));
  candidates.erase(std::unique(candidates.begin(), candidates.end()), candidates.end());
  const std::vector<Entity> byScan = sliversByScan(scanned, f.slivers());
  for (Entity t : byScan) EXPECT_TRUE(std::binary_search(candidates.begin(), candidates.end(), t)) << t.index;
  EXPECT_GT(a.moved + a.inserted, 0) << "the fill should have folds to take out";
}
