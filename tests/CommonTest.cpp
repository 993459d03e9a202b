#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <random>
#include <vector>

#include "common/Check.h"
#include "common/EntityId.h"
#include "common/Error.h"
#include "common/Memory.h"
#include "common/Parallel.h"
#include "common/Predicates.h"

using namespace galm;

TEST(Predicates, PositiveTetIsPositive) {
  Vec3 a(0, 0, 0), b(1, 0, 0), c(0, 1, 0), d(0, 0, 1);
  EXPECT_GT(orient3d(a, b, c, d), 0.0);
  EXPECT_LT(orient3d(a, c, b, d), 0.0);
  EXPECT_NEAR(tetVolume(a, b, c, d), 1.0 / 6.0, 1e-15);
}

TEST(Predicates, ExactOnNearlyCoplanarPoints) {
  // d lies exactly in the plane z = 0 (coplanar): the exact predicate returns zero where a
  // naive determinant of these magnitudes can return rounding noise of either sign.
  Vec3 a(1e10, 1e10, 0), b(1e10 + 1, 1e10, 0), c(1e10, 1e10 + 1, 0), d(1e10 + 0.5, 1e10 + 0.5, 0);
  EXPECT_EQ(orient3d(a, b, c, d), 0.0);
  Vec3 e(1e10 + 0.5, 1e10 + 0.5, 1e-30);
  EXPECT_GT(orient3d(a, b, c, e), 0.0);
}

// Nearly coplanar quads with integer coordinates up to 2^25 (a fifth of them exactly coplanar), whose determinant is exact in
// 128-bit integers, scaled by powers of two (exact), from a part a millionth of a unit
// across to one of ten million: the sign must be the exact one at every scale. (libtet's
// orient3d, with the static filter its exactinit sets for a unit box, got 15% of these
// wrong at 100 units.)
TEST(Predicates, SignIsExactForNearlyCoplanarPointsAtEveryScale) {
  std::mt19937_64 random(7);
  std::uniform_int_distribution<int64_t> coordinate(-(int64_t(1) << 25), int64_t(1) << 25);
  std::uniform_int_distribution<int64_t> nudge(-2, 2);
  std::uniform_real_distribution<double> weight(-1.0, 1.0);
  std::uniform_int_distribution<int> multiple(-1, 2);
  int positive = 0, negative = 0, zero = 0;
  for (int i = 0; i < 20000; ++i) {
    int64_t p[4][3];
    for (int k = 0; k < 3; ++k)
      for (int j = 0; j < 3; ++j) p[j][k] = coordinate(random);
    if (i % 5 == 0) {
      // Exactly coplanar: d = a + m (b - a) + n (c - a) for small integers m, n.
      const int m = multiple(random), n = multiple(random);
      for (int k = 0; k < 3; ++k) p[3][k] = p[0][k] + m * (p[1][k] - p[0][k]) + n * (p[2][k] - p[0][k]);
    } else {
      const double s = weight(random), t = weight(random);
      for (int k = 0; k < 3; ++k)
        p[3][k] = p[0][k] + std::llround(s * double(p[1][k] - p[0][k]) + t * double(p[2][k] - p[0][k])) + nudge(random);
    }
    // galm's convention: det[b - a, c - a, d - a].
    __int128 e[3][3];
    for (int j = 0; j < 3; ++j)
      for (int k = 0; k < 3; ++k) e[j][k] = __int128(p[j + 1][k] - p[0][k]);
    const __int128 det = e[0][0] * (e[1][1] * e[2][2] - e[1][2] * e[2][1]) -
                         e[0][1] * (e[1][0] * e[2][2] - e[1][2] * e[2][0]) +
                         e[0][2] * (e[1][0] * e[2][1] - e[1][1] * e[2][0]);
    const int sign = det > 0 ? 1 : det < 0 ? -1 : 0;
    (sign > 0 ? positive : sign < 0 ? negative : zero) += 1;
    for (const double scale : {0x1p-45, 0x1p-20, 1.0, 0x1p-18 * 100, 0x1p-2}) {
      Vec3 x[4];
      for (int j = 0; j < 4; ++j) x[j] = scale * Vec3(double(p[j][0]), double(p[j][1]), double(p[j][2]));
      const double o = orient3d(x[0], x[1], x[2], x[3]);
      ASSERT_EQ((o > 0) - (o < 0), sign) << "quad " << i << " at scale " << scale;
    }
  }
  // The quads exercise all three answers.
  EXPECT_GT(positive, 1000);
  EXPECT_GT(negative, 1000);
  EXPECT_GT(zero, 2000);
}

TEST(Errors, KindsMapToExitCodes) {
  EXPECT_EQ(exitCodeOf(ErrorKind::Usage), 2);
  EXPECT_EQ(exitCodeOf(ErrorKind::Input), 3);
  EXPECT_EQ(exitCodeOf(ErrorKind::Meshing), 4);
  try {
    GALM_CHECK(1 + 1 == 3, "arithmetic");
    FAIL() << "check did not throw";
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::Internal);
    EXPECT_NE(std::string(e.what()).find("arithmetic"), std::string::npos);
  }
}

TEST(EntityIds, Printing) {
  EXPECT_EQ(toString(EntityId{2, 17}), "F17");
  EXPECT_EQ(toString(EntityId{3, 0}), "R0");
  EXPECT_EQ(toString(EntityId{}), "none");
  EXPECT_LT((EntityId{1, 5}), (EntityId{2, 0}));
}

// prefault faults pages in without changing what they hold: a filled block keeps its
// bytes (whole, and from an unaligned start), and a vector's reserved room, faulted
// before it is used, takes its elements as before. Ranges smaller than a page are no-ops.
TEST(Memory, PrefaultKeepsContentsAndReservedRoomStaysUsable) {
  std::vector<uint32_t> filled(size_t(6) << 20);
  for (size_t i = 0; i < filled.size(); ++i) filled[i] = uint32_t(i * 2654435761u);
  const std::vector<uint32_t> copy = filled;
  for (int threads : {1, 2}) {
    setThreadCount(threads);
    prefault(filled.data(), filled.size() * sizeof(uint32_t));
    prefault(reinterpret_cast<char*>(filled.data()) + 3, filled.size() * sizeof(uint32_t) - 7);
    prefault(filled.data() + 5, 17);
    EXPECT_EQ(filled, copy) << threads << " threads";
  }
  setThreadCount(0);
  std::vector<uint64_t> room;
  room.reserve(size_t(3) << 20);
  room.push_back(7);
  prefault(room.data() + room.size(), (room.capacity() - room.size()) * sizeof(uint64_t));
  EXPECT_EQ(room[0], 7u);
  for (uint64_t i = 1; i < room.capacity(); ++i) room.push_back(i);
  for (uint64_t i = 1; i < room.size(); ++i) ASSERT_EQ(room[size_t(i)], i);
  prefault(nullptr, 0);
}
