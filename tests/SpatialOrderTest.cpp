// The Morton order of points (common/SpatialOrder.h) and the huge-page tunable
// (common/HugePages.h): the two process-wide aids to the bulk build's speed.
#include <gtest/gtest.h>

#include <algorithm>
#include <vector>

#include "common/HugePages.h"
#include "common/SpatialOrder.h"

using namespace galm;

// The four corners of a square in Z order: (0,0), (1,0), (0,1), (1,1), whatever the order
// they come in.
TEST(SpatialOrder, TheCornersOfASquareComeInZOrder) {
  const std::vector<Vec3> p = {Vec3(1, 1, 0), Vec3(0, 1, 0), Vec3(1, 0, 0), Vec3(0, 0, 0)};
  EXPECT_EQ(mortonOrder(p), (std::vector<size_t>{3, 2, 1, 0}));
}

// A grid's points, shuffled: the order is a permutation, the same for the grid scaled and
// moved (the bounding box goes with it), and ties (equal points) keep their index order.
TEST(SpatialOrder, TheOrderIsAPermutationAlikeAtAnyScaleWithTiesByIndex) {
  std::vector<Vec3> p;
  for (int i = 0; i < 7; ++i)
    for (int j = 0; j < 5; ++j)
      for (int k = 0; k < 3; ++k) p.push_back(Vec3((i * 37) % 7, (j * 3) % 5, k));
  p.push_back(p[4]);  // a tie with point 4
  const std::vector<size_t> order = mortonOrder(p);
  std::vector<size_t> sorted = order;
  std::sort(sorted.begin(), sorted.end());
  for (size_t i = 0; i < sorted.size(); ++i) ASSERT_EQ(sorted[i], i);
  std::vector<Vec3> moved;
  for (const Vec3& x : p) moved.push_back(1e-3 * x + Vec3(5, -2, 1));
  EXPECT_EQ(mortonOrder(moved), order);
  const auto at4 = std::find(order.begin(), order.end(), size_t(4));
  ASSERT_NE(at4 + 1, order.end());
  EXPECT_EQ(*(at4 + 1), p.size() - 1) << "equal points next to each other, by index";
}

// Neighbours on a line stay neighbours: points along one axis come in their axis order.
TEST(SpatialOrder, PointsOnALineComeInTheirOrderAlongIt) {
  std::vector<Vec3> p;
  for (int i = 9; i >= 0; --i) p.push_back(Vec3(0, 0.1 * i, 0));
  const std::vector<size_t> order = mortonOrder(p);
  for (size_t k = 0; k < order.size(); ++k) EXPECT_EQ(order[k], p.size() - 1 - k);
}

TEST(HugePages, TheTunableIsAddedOnlyInMadviseModeWhenNotSetAlready) {
  EXPECT_EQ(hugePageTunables(nullptr, "madvise", false), std::string("glibc.malloc.hugetlb=1"));
  EXPECT_EQ(hugePageTunables("glibc.malloc.arena_max=2", "madvise", false),
            std::string("glibc.malloc.arena_max=2:glibc.malloc.hugetlb=1"));
  // A user's own setting, 0 included, is kept.
  EXPECT_FALSE(hugePageTunables("glibc.malloc.hugetlb=0", "madvise", false));
  // "always" gives huge pages without it, "never" none with it; an unreadable mode: leave it.
  EXPECT_FALSE(hugePageTunables(nullptr, "always", false));
  EXPECT_FALSE(hugePageTunables(nullptr, "never", false));
  EXPECT_FALSE(hugePageTunables(nullptr, "", false));
  // GALM_NO_HUGE_PAGES.
  EXPECT_FALSE(hugePageTunables(nullptr, "madvise", true));
}
