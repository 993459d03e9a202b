// Boundary layer prisms as three tets (thesis 7.3, 7.7, Fig. 7.8) and their validity (6.2.3).
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <map>
#include <set>
#include <span>
#include <stdexcept>
#include <vector>

#include "attrib/SpacingLaws.h"
#include "common/Predicates.h"
#include "layers/GrowthCurve.h"
#include "layers/PrismTemplates.h"
#include "ExpectError.h"

namespace galm::layers {
namespace {

using TetSet = std::set<std::set<int>>;  // tets as vertex sets (orientation checked apart)

TetSet asSet(const PrismTets& tets) {
  TetSet s;
  for (const auto& t : tets) s.insert(std::set<int>(t.begin(), t.end()));
  return s;
}

// All permutations of three distinct IDs.
std::vector<std::array<int, 3>> idPermutations() {
  std::array<int, 3> ids = {10, 20, 30};
  std::vector<std::array<int, 3>> all;
  do all.push_back(ids);
  while (std::next_permutation(ids.begin(), ids.end()));
  return all;
}

// Right prism over (0,0,0) (2,0,0) (0,1,0), height 3: volume 1 * 3 = 3.
std::array<Vec3, 6> rightPrism() {
  const Vec3 a0(0, 0, 0), a1(2, 0, 0), a2(0, 1, 0), up(0, 0, 3);
  return {a0, a1, a2, a0 + up, a1 + up, a2 + up};
}

// Diagonal edges of the tets on prism quad side s (edges joining the bottom of one base
// vertex of the side to the top of the other), as {bottom, top} local indices.
std::set<std::array<int, 2>> diagonalsOnSide(const PrismTets& tets, int side) {
  const int a = side, b = (side + 1) % 3;
  std::set<std::array<int, 2>> found;
  for (const auto& t : tets)
    for (int i = 0; i < 4; ++i)
      for (int j = 0; j < 4; ++j) {
        const int u = t[i], w = t[j];
        if ((u == a && w == b + 3) || (u == b && w == a + 3)) found.insert({u, w});
      }
  return found;
}

TEST(PrismTemplates, QuadDiagonalFollowsVertexIds) {
  EXPECT_EQ(quadDiagonal(3, 8), (std::array<int, 2>{0, 2}));  // a -> b'
  EXPECT_EQ(quadDiagonal(8, 3), (std::array<int, 2>{1, 3}));  // b -> a'
  galm::testing::expectErrorOfKind([&] { (void)(quadDiagonal(4, 4)); }, galm::ErrorKind::Internal);
  // Prism side 1 runs over base vertices 1, 2; ID(2) < ID(1): diagonal 2 -> 4 (top of 1).
  EXPECT_EQ(prismQuadDiagonal({5, 9, 7}, 1), (std::array<int, 2>{2, 4}));
  EXPECT_EQ(prismQuadDiagonal({5, 9, 7}, 2), (std::array<int, 2>{0, 5}));
  EXPECT_EQ(prismQuadDiagonal({5, 9, 7}, 0), (std::array<int, 2>{0, 4}));
}

TEST(PrismTemplates, EveryPermutationCoversTheRightPrismPositively) {
  const std::array<Vec3, 6> p = rightPrism();
  for (const auto& ids : idPermutations()) {
    const PrismTets tets = splitPrism(ids);
    double volume = 0;
    std::set<int> used;
    for (const auto& t : tets) {
      EXPECT_EQ(std::set<int>(t.begin(), t.end()).size(), 4u);
      EXPECT_GT(orient3d(p[t[0]], p[t[1]], p[t[2]], p[t[3]]), 0.0);
      const double v = tetVolume(p[t[0]], p[t[1]], p[t[2]], p[t[3]]);
      EXPECT_GT(v, 0.0);
      volume += v;
      used.insert(t.begin(), t.end());
    }
    // Positive tets inside the convex prism whose volumes sum to its volume tile it.
    EXPECT_NEAR(volume, 3.0, 1e-14);
    EXPECT_EQ(used.size(), 6u);
    EXPECT_EQ(asSet(tets).size(), 3u);
    // The six-ID overload decides by the base IDs only.
    EXPECT_EQ(splitPrism(std::array<int, 6>{ids[0], ids[1], ids[2], 99, 98, 97}), tets);
  }
}

TEST(PrismTemplates, TetsUseTheQuadDiagonalsOfTheIdRule) {
  for (const auto& ids : idPermutations()) {
    const PrismTets tets = splitPrism(ids);
    for (int side = 0; side < 3; ++side) {
      const auto found = diagonalsOnSide(tets, side);
      ASSERT_EQ(found.size(), 1u) << "side " << side;  // one diagonal per quad, never both
      const std::array<int, 2> want = prismQuadDiagonal(ids, side);
      EXPECT_EQ(*found.begin(), want);
      // From the bottom of the lower-ID vertex (7.3).
      const int a = side, b = (side + 1) % 3;
      EXPECT_EQ(want[0], ids[a] < ids[b] ? a : b);
    }
    // The reference (lowest ID) is the base vertex carrying two diagonals.
    const PrismSplit split = splitPrismByTemplate(ids);
    int bottoms[3] = {0, 0, 0};
    for (int side = 0; side < 3; ++side) ++bottoms[(*diagonalsOnSide(tets, side).begin())[0]];
    EXPECT_EQ(bottoms[split.reference], 2);
    EXPECT_EQ(ids[split.reference], 10);
  }
}

TEST(PrismTemplates, OnlyTheTwoTemplatesOfFig78Occur) {
  // A and B are mirror images, not rotations of each other.
  for (int r = 0; r < 3; ++r) {
    PrismTets rotated = templateTets(PrismTemplate::A);
    for (auto& t : rotated)
      for (int& v : t) v = rotatePrismIndex(v, r);
    EXPECT_NE(asSet(rotated), asSet(templateTets(PrismTemplate::B))) << "rotation " << r;
  }
  std::map<PrismTemplate, int> seen;
  for (const auto& ids : idPermutations()) {
    const PrismSplit split = splitPrismByTemplate(ids);
    // Rotate back so the reference is vertex 0: the split must be one of the two templates.
    PrismTets canonical = split.tets;
    for (auto& t : canonical)
      for (int& v : t) v = rotatePrismIndex(v, (3 - split.reference) % 3);
    const TetSet c = asSet(canonical);
    const bool isA = c == asSet(templateTets(PrismTemplate::A));
    const bool isB = c == asSet(templateTets(PrismTemplate::B));
    EXPECT_TRUE(isA != isB);
    EXPECT_EQ(isA, split.kind == PrismTemplate::A);
    ++seen[split.kind];
  }
  EXPECT_EQ(seen[PrismTemplate::A], 3);
  EXPECT_EQ(seen[PrismTemplate::B], 3);
}

TEST(PrismTemplates, NeighbouringPrismsSplitTheirSharedQuadAlike) {
  // Triangles (P Q R) and (Q S R), counter-clockwise from above, share edge Q-R; try every
  // assignment of four global IDs to P Q R S.
  const Vec3 xyz[4] = {Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0, 1, 0), Vec3(1, 1, 0)};
  const int P = 0, Q = 1, R = 2, S = 3;
  const std::array<int, 3> tri1 = {P, Q, R}, tri2 = {Q, S, R};
  std::array<int, 4> gid = {11, 23, 37, 42};
  do {
    // Diagonal of the shared quad as {(global ID, level), (global ID, level)} from each prism.
    auto sharedDiagonal = [&](const std::array<int, 3>& tri) {
      const std::array<int, 3> ids = {gid[tri[0]], gid[tri[1]], gid[tri[2]]};
      const PrismTets tets = splitPrism(ids);
      // Positive with real points too.
      std::array<Vec3, 6> pts;
      for (int i = 0; i < 3; ++i) {
        pts[i] = xyz[tri[i]];
        pts[i + 3] = xyz[tri[i]] + Vec3(0, 0, 0.5);
      }
      for (const auto& t : tets) EXPECT_GT(orient3d(pts[t[0]], pts[t[1]], pts[t[2]], pts[t[3]]), 0);
      for (int side = 0; side < 3; ++side) {
        const int a = tri[side], b = tri[(side + 1) % 3];
        if (std::set<int>{a, b} != std::set<int>{Q, R}) continue;
        const auto found = diagonalsOnSide(tets, side);
        EXPECT_EQ(found.size(), 1u);
        const auto d = *found.begin();
        return std::set<std::pair<int, int>>{{ids[d[0] % 3], d[0] / 3}, {ids[d[1] % 3], d[1] / 3}};
      }
      ADD_FAILURE() << "shared edge not found";
      return std::set<std::pair<int, int>>{};
    };
    const auto d1 = sharedDiagonal(tri1), d2 = sharedDiagonal(tri2);
    EXPECT_EQ(d1, d2) << gid[0] << " " << gid[1] << " " << gid[2] << " " << gid[3];
    // And it starts at the bottom of the lower-ID end of Q-R.
    EXPECT_TRUE(d1.count({std::min(gid[Q], gid[R]), 0}));
    EXPECT_TRUE(d1.count({std::max(gid[Q], gid[R]), 1}));
  } while (std::next_permutation(gid.begin(), gid.end()));
}

TEST(PrismTemplates, RejectsRepeatedIds) {
  galm::testing::expectErrorOfKind(
      [&] { (void)(splitPrism(std::array<int, 3>{1, 2, 1})); }, galm::ErrorKind::Internal);
}

// ---- validity (6.2.3) -----------------------------------------------------------------

TEST(PrismCheck, RightPrismIsValid) {
  for (const auto& ids : idPermutations()) {
    const PrismCheck c = checkPrism(rightPrism(), ids);
    EXPECT_TRUE(c.valid);
    for (bool pos : c.positive) EXPECT_TRUE(pos);
    EXPECT_LT(c.maxDihedralDeg, kDefaultMaxDihedralDeg);
    EXPECT_GE(c.maxDihedralDeg, 90.0);  // the vertical quads meet the base at right angles
    EXPECT_GE(c.worstTet, 0);
  }
}

TEST(PrismCheck, ThinFirstLayerIsValid) {
  // A first layer 1e-6 thick over an equilateral triangle: flat but well-shaped tets; the
  // vertical faces stay at 90 degrees to the nearly horizontal ones.
  const Vec3 a0(0, 0, 0), a1(1, 0, 0), a2(0.5, std::sqrt(3.0) / 2, 0), up(0, 0, 1e-6);
  const std::array<Vec3, 6> p = {a0, a1, a2, a0 + up, a1 + up, a2 + up};
  const PrismCheck c = checkPrism(p, {4, 1, 8});
  EXPECT_TRUE(c.valid);
  EXPECT_LT(c.maxDihedralDeg, 90.01);
}

TEST(PrismCheck, InvertedPrismIsInvalid) {
  std::array<Vec3, 6> p = rightPrism();
  for (int i = 3; i < 6; ++i) p[i].z() = -3;  // top below the bottom
  for (const auto& ids : idPermutations()) {
    const PrismCheck c = checkPrism(p, ids);
    EXPECT_FALSE(c.valid);
    for (bool pos : c.positive) EXPECT_FALSE(pos);
  }
  // Only one top node dropped below the base plane: some tet inverts.
  std::array<Vec3, 6> q = rightPrism();
  q[5].z() = -0.1;
  for (const auto& ids : idPermutations()) {
    const PrismCheck c = checkPrism(q, ids);
    EXPECT_FALSE(c.valid);
    EXPECT_TRUE(std::find(c.positive.begin(), c.positive.end(), false) != c.positive.end());
  }
}

TEST(PrismCheck, ShearedPrismFailsTheDihedralBound) {
  // x += 40 z keeps every volume (and sign) but flattens the tets: growth curves leaning far
  // from the face normal.
  std::array<Vec3, 6> p = rightPrism();
  for (auto& x : p) x.x() += 40.0 * x.z();
  for (const auto& ids : idPermutations()) {
    const PrismCheck c = checkPrism(p, ids);
    for (bool pos : c.positive) EXPECT_TRUE(pos);
    EXPECT_GT(c.maxDihedralDeg, kDefaultMaxDihedralDeg);
    EXPECT_FALSE(c.valid);
    // The bound is an option: just above the worst angle, the same prism passes.
    PrismCheckOptions loose;
    loose.maxDihedralDeg = c.maxDihedralDeg + 0.5;
    EXPECT_TRUE(checkPrism(p, ids, loose).valid);
  }
}

TEST(PrismCheck, StackOfLayersOnGrowthCurves) {
  attrib::LayerParams params;
  params.first = 0.01;
  params.ratio = 1.2;
  params.count = 5;
  const attrib::LayerStack stack = attrib::resolveLayers(params);
  const Vec3 base[3] = {Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0, 1, 0)};
  std::array<std::vector<Vec3>, 3> curves;
  for (int i = 0; i < 3; ++i) curves[i] = placeStraightNodes(base[i], Vec3::UnitZ(), stack);
  auto spans = [&] {
    return std::array<std::span<const Vec3>, 3>{curves[0], curves[1], curves[2]};
  };
  const std::array<int, 3> ids = {30, 10, 20};

  PrismStackCheck s = checkPrismStack(spans(), ids);
  EXPECT_TRUE(s.valid);
  EXPECT_EQ(s.layers.size(), 5u);
  EXPECT_EQ(s.firstInvalid, -1);

  // Node 4 of the first curve pushed below node 3: layer 3 (nodes 3, 4) inverts.
  curves[0][4] = curves[0][3] - Vec3(0, 0, 0.005);
  s = checkPrismStack(spans(), ids);
  EXPECT_FALSE(s.valid);
  EXPECT_EQ(s.firstInvalid, 3);
  EXPECT_FALSE(s.layers[3].valid);
  EXPECT_TRUE(s.layers[2].valid);

  // Unequal curves: the shortest decides the number of prisms (7.7).
  curves[0] = placeStraightNodes(base[0], Vec3::UnitZ(), stack);
  curves[2].resize(3);
  s = checkPrismStack(spans(), ids);
  EXPECT_TRUE(s.valid);
  EXPECT_EQ(s.layers.size(), 2u);
}

}  // namespace
}  // namespace galm::layers
