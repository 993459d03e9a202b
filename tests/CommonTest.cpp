#include <gtest/gtest.h>

#include "common/Check.h"
#include "common/EntityId.h"
#include "common/Error.h"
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
