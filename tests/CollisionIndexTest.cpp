// The collision index of the repair's local re-checks (LayerCollisions.h): after moves
// inside their bounds, the pairs found around the moved triangles plus the pairs of
// unmoved ones equal a whole check; a move out of a triangle's bound is refused.
#include <gtest/gtest.h>

#include <algorithm>
#include <random>
#include <set>

#include "common/Error.h"
#include "common/Parallel.h"
#include "layers/LayerCollisions.h"

using namespace galm;
using namespace galm::layers;

namespace {

// A random small triangle near c with node identities 3i .. 3i + 2.
CheckedTriangle randomTriangle(std::mt19937& rng, const Vec3& c, int i, double clearance) {
  std::uniform_real_distribution<double> u(-0.1, 0.1);
  CheckedTriangle t;
  for (int k = 0; k < 3; ++k) t.points[k] = c + Vec3(u(rng), u(rng), u(rng)), t.nodes[k] = 3 * i + k;
  t.clearance = clearance;
  t.oriented = false;
  return t;
}

Box3 boxAround(const Vec3& c, double half) {
  return Box3{c - Vec3::Constant(half), c + Vec3::Constant(half)};
}

}  // namespace

TEST(CollisionIndex, LocalRecheckEqualsAWholeCheck) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> where(0, 1);
  const int n = 400;
  std::vector<Vec3> centre;
  std::vector<CheckedTriangle> tris;
  std::vector<Box3> bounds;
  for (int i = 0; i < n; ++i) {
    centre.push_back(Vec3(where(rng), where(rng), where(rng)));
    tris.push_back(randomTriangle(rng, centre.back(), i, 0.01));
    bounds.push_back(boxAround(centre.back(), 0.1 + 0.01));
  }
  CollisionIndex index(tris, bounds, std::vector<char>(n, 1));
  std::vector<std::pair<int, int>> pairs = index.all(1 << 20);
  EXPECT_EQ(pairs, findIntersectingTriangles(tris, 1 << 20));
  ASSERT_GT(pairs.size(), 0u);
  for (int round = 0; round < 5; ++round) {
    std::set<int> moved;
    for (int k = 0; k < 40; ++k) moved.insert(int(where(rng) * n) % n);
    for (int i : moved) index.update(i, randomTriangle(rng, centre[i], i, 0.01), true);
    std::vector<std::pair<int, int>> kept;
    for (const auto& p : pairs)
      if (!moved.count(p.first) && !moved.count(p.second)) kept.push_back(p);
    const auto fresh = index.around(std::vector<int>(moved.begin(), moved.end()), 1 << 20);
    std::vector<std::pair<int, int>> local;
    std::set_union(kept.begin(), kept.end(), fresh.begin(), fresh.end(),
                   std::back_inserter(local));
    pairs = index.all(1 << 20);
    EXPECT_EQ(local, pairs) << "round " << round;
  }
}

TEST(CollisionIndex, InactiveTrianglesAreNotTestedAndBoundsAreKept) {
  const CheckedTriangle a{{Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0, 1, 0)}, {0, 1, 2}};
  const CheckedTriangle b{{Vec3(0.2, 0.2, -1), Vec3(0.2, 0.2, 1), Vec3(0.3, 0.3, 1)}, {3, 4, 5}};
  CollisionIndex index({a, b}, {boxAround(Vec3(0.5, 0.5, 0), 1), boxAround(Vec3(0.2, 0.2, 0), 1.1)},
                       {1, 1});
  EXPECT_EQ(index.all(10).size(), 1u);
  index.update(1, b, false);
  EXPECT_TRUE(index.all(10).empty());
  EXPECT_TRUE(index.around({0, 1}, 10).empty());
  CheckedTriangle far = b;
  for (Vec3& p : far.points) p.x() += 5;
  EXPECT_THROW(index.update(1, far, true), Error);
}

// findIntersectingTriangles cuts the boxes into slabs along x above 2 * 16384 triangles and
// searches the slabs in parallel: the pairs must be those the index's R-tree finds, each
// once, whatever the thread count, with many triangles at one x (a cut there) included.
TEST(CollisionIndex, SlabbedSweepFindsTheTreesPairsOnceOnAnyThreadCount) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> where(0, 1), offset(-0.01, 0.01);
  const int n = 70000;  // four slabs
  std::vector<CheckedTriangle> tris;
  std::vector<Box3> bounds;
  for (int i = 0; i < n; ++i) {
    Vec3 c(where(rng), where(rng), where(rng));
    CheckedTriangle t;
    for (int k = 0; k < 3; ++k) t.points[k] = c + Vec3(offset(rng), offset(rng), offset(rng)), t.nodes[k] = 3 * i + k;
    if (i % 3 == 0) t.points[0].x() = t.points[1].x() = t.points[2].x() = 0.5;  // a plane of lower x at 0.5
    t.clearance = 0.002;
    t.oriented = false;
    tris.push_back(t);
    Box3 b{t.points[0], t.points[0]};
    for (const Vec3& p : t.points) b.lo = b.lo.cwiseMin(p), b.hi = b.hi.cwiseMax(p);
    b.lo.array() -= t.clearance;
    b.hi.array() += t.clearance;
    bounds.push_back(b);
  }
  CollisionIndex index(tris, bounds, std::vector<char>(size_t(n), 1));
  std::vector<int> everyone(static_cast<size_t>(n));
  for (int i = 0; i < n; ++i) everyone[size_t(i)] = i;
  const auto byTree = index.around(everyone, 1 << 30);
  ASSERT_GT(byTree.size(), 1000u);
  setThreadCount(1);
  const auto one = findIntersectingTriangles(tris, 1 << 30);
  setThreadCount(2);
  const auto two = findIntersectingTriangles(tris, 1 << 30);
  setThreadCount(0);
  EXPECT_EQ(one, byTree);
  EXPECT_EQ(two, byTree);
  // Cut short: the smallest pairs.
  const auto few = findIntersectingTriangles(tris, 10);
  const std::vector<std::pair<int, int>> smallest(byTree.begin(), byTree.begin() + 10);
  EXPECT_EQ(few, smallest);
}
