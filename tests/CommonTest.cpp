#include <gtest/gtest.h>

#include <cstdint>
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
