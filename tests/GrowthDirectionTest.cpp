// Growth directions (thesis 5.3, 5.7) and growth-curve nodes (5.8): exact small cases.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <stdexcept>
#include <vector>

#include "attrib/SpacingLaws.h"
#include "layers/GrowthCurve.h"
#include "layers/GrowthDirection.h"
#include "ExpectError.h"

namespace galm::layers {
namespace {

constexpr double kEps = 1e-14;

void expectVecNear(const Vec3& got, const Vec3& want, double tol) {
  EXPECT_NEAR(got.x(), want.x(), tol);
  EXPECT_NEAR(got.y(), want.y(), tol);
  EXPECT_NEAR(got.z(), want.z(), tol);
}

TEST(GrowthDirection, OneNormalIsItself) {
  const std::vector<Vec3> n = {Vec3(0.6, 0, 0.8)};
  const GrowthDirection d = growthDirection(n);
  expectVecNear(d.direction, n[0], kEps);
  EXPECT_NEAR(d.minDot, 1.0, kEps);
  EXPECT_TRUE(d.visible);
}

TEST(GrowthDirection, BoxCornerIsTheDiagonal) {
  const std::vector<Vec3> n = {Vec3::UnitX(), Vec3::UnitY(), Vec3::UnitZ()};
  const GrowthDirection d = growthDirection(n);
  expectVecNear(d.direction, Vec3(1, 1, 1) / std::sqrt(3.0), kEps);
  EXPECT_NEAR(d.minDot, 1.0 / std::sqrt(3.0), kEps);
  EXPECT_TRUE(d.visible);
  // The average is the same here (symmetric set): both methods must agree.
  const GrowthDirection avg = averageNormalDirection(n);
  expectVecNear(avg.direction, d.direction, kEps);
}

TEST(GrowthDirection, TwoNormalsAtRightAngleGiveTheBisector) {
  const std::vector<Vec3> n = {Vec3::UnitX(), Vec3::UnitZ()};
  const GrowthDirection d = growthDirection(n);
  expectVecNear(d.direction, Vec3(1, 0, 1) / std::sqrt(2.0), kEps);
  EXPECT_NEAR(d.minDot, 1.0 / std::sqrt(2.0), kEps);
  EXPECT_TRUE(d.visible);
}

TEST(GrowthDirection, UnnormalisedInputIsNormalised) {
  const std::vector<Vec3> n = {3.0 * Vec3::UnitX(), 0.5 * Vec3::UnitY()};
  const GrowthDirection d = growthDirection(n);
  expectVecNear(d.direction, Vec3(1, 1, 0) / std::sqrt(2.0), kEps);
}

TEST(GrowthDirection, MoreThanAHemisphereIsNotVisible) {
  // Directions of a regular tetrahedron's vertices: the origin is strictly inside their hull,
  // so no direction sees all four. The best is one of them (min dot -1/3 with the others).
  const double s = 1.0 / std::sqrt(3.0);
  const std::vector<Vec3> n = {Vec3(s, s, s), Vec3(s, -s, -s), Vec3(-s, s, -s),
                               Vec3(-s, -s, s)};
  const GrowthDirection d = growthDirection(n);
  EXPECT_FALSE(d.visible);
  EXPECT_NEAR(d.minDot, -1.0 / 3.0, 1e-14);
  EXPECT_FALSE(averageNormalDirection(n).visible);  // the normals cancel out

  // Two opposite normals: every direction normal to them ties at 0, still not visible.
  const std::vector<Vec3> opposite = {Vec3::UnitZ(), -Vec3::UnitZ()};
  const GrowthDirection o = growthDirection(opposite);
  EXPECT_FALSE(o.visible);
  EXPECT_NEAR(o.minDot, 0.0, kEps);
  EXPECT_NEAR(o.direction.z(), 0.0, kEps);

  // A fan over more than half a great circle plus a cap: (1,0,0), (-1,0,0.2), (0,-1,0),
  // (0,1,0): the first two force d.x ~ 0, the last two d.y ~ 0, leaving d = z with 0.
  const std::vector<Vec3> fan = {Vec3::UnitX(), Vec3(-1, 0, 0.2).normalized(), Vec3::UnitY(),
                                 -Vec3::UnitY()};
  const GrowthDirection f = growthDirection(fan);
  EXPECT_FALSE(f.visible);
  EXPECT_LE(f.minDot, 0.0);
}

TEST(GrowthDirection, MaxMinBeatsTheAverageOnAOneSidedCluster) {
  // Three normals at 60 degrees from z on the +x side (azimuths 0, +-60 degrees) and one at
  // 60 degrees on the -x side. With s = sin 60 = sqrt3/2, c = cos 60 = 1/2:
  //   A1 = (s, 0, c), A2,3 = (s/2, +-s sqrt3/2, c), B = (-s, 0, c).
  // Max-min: z = (A1 + B) / 2c lies in the cone of A1 and B, which are equidistant from it,
  // and every normal has z-component c, so the optimum is z with min dot c = 1/2.
  // Average: sum = (s + s - s, 0, 4c) = (s, 0, 2), |sum| = sqrt(3/4 + 4) = sqrt19 / 2;
  //   B . sum = -3/4 + 1 = 1/4, so the average's min dot is (1/4)(2/sqrt19) = 1/(2 sqrt19).
  const double s = std::sqrt(3.0) / 2.0, c = 0.5;
  const std::vector<Vec3> n = {Vec3(s, 0, c), Vec3(s / 2, s * s, c), Vec3(s / 2, -s * s, c),
                               Vec3(-s, 0, c)};
  for (const Vec3& v : n) ASSERT_NEAR(v.norm(), 1.0, 1e-15);

  const GrowthDirection best = growthDirection(n);
  expectVecNear(best.direction, Vec3::UnitZ(), 1e-14);
  EXPECT_NEAR(best.minDot, 0.5, 1e-14);
  EXPECT_TRUE(best.visible);

  const GrowthDirection avg = averageNormalDirection(n);
  expectVecNear(avg.direction, Vec3(s, 0, 2) / (std::sqrt(19.0) / 2.0), 1e-14);
  EXPECT_NEAR(avg.minDot, 1.0 / (2.0 * std::sqrt(19.0)), 1e-14);
  // The margin, by hand: 1/2 - 1/(2 sqrt19) = 0.38529...
  EXPECT_NEAR(best.minDot - avg.minDot, 0.5 - 0.5 / std::sqrt(19.0), 1e-14);
  EXPECT_GT(best.minDot - avg.minDot, 0.385);
}

TEST(GrowthDirection, TiltedClusterWhereTheAverageIsInvisible) {
  // Three equal normals at 60 degrees on one side, one on the other: the average is pulled
  // so far that it no longer sees B (dot -1/(2 sqrt7)), the max-min direction still does (1/2).
  const double s = std::sqrt(3.0) / 2.0, c = 0.5;
  const std::vector<Vec3> n = {Vec3(s, 0, c), Vec3(s, 0, c), Vec3(s, 0, c), Vec3(-s, 0, c)};
  EXPECT_NEAR(growthDirection(n).minDot, 0.5, 1e-14);
  const GrowthDirection avg = averageNormalDirection(n);
  EXPECT_NEAR(avg.minDot, -0.5 / std::sqrt(7.0), 1e-14);
  EXPECT_FALSE(avg.visible);
}

TEST(GrowthDirection, NoSampledDirectionDoesBetter) {
  // Random sets in a cone around z: the answer must be at least as good as every direction
  // of a fine sphere sampling and of the average normal, and locally optimal.
  std::mt19937 rng(12345);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int trial = 0; trial < 40; ++trial) {
    std::vector<Vec3> n;
    const int count = 2 + trial % 6;
    for (int i = 0; i < count; ++i) n.push_back(Vec3(u(rng), u(rng), 0.3 + u(rng)).normalized());
    const GrowthDirection d = growthDirection(n);
    EXPECT_NEAR(d.direction.norm(), 1.0, 1e-14);
    EXPECT_NEAR(d.minDot, minDotWith(d.direction, n), 1e-15);
    EXPECT_GE(d.minDot, averageNormalDirection(n).minDot - 1e-14);
    double sampled = -2;
    const int m = 200;
    for (int i = 0; i <= m; ++i) {
      const double theta = M_PI * i / m;
      for (int j = 0; j < 2 * m; ++j) {
        const double phi = M_PI * j / m;
        const Vec3 dir(std::sin(theta) * std::cos(phi), std::sin(theta) * std::sin(phi),
                       std::cos(theta));
        sampled = std::max(sampled, minDotWith(dir, n));
      }
    }
    EXPECT_GE(d.minDot, sampled - 1e-12) << "trial " << trial;
    for (int k = 0; k < 200; ++k) {
      const Vec3 nudged = (d.direction + 1e-4 * Vec3(u(rng), u(rng), u(rng))).normalized();
      EXPECT_LE(minDotWith(nudged, n), d.minDot + 1e-12) << "trial " << trial;
    }
  }
}

TEST(GrowthDirection, RejectsEmptyAndZeroNormals) {
  galm::testing::expectErrorOfKind(
      [&] { (void)(growthDirection(std::vector<Vec3>{})); }, galm::ErrorKind::Internal);
  galm::testing::expectErrorOfKind(
      [&] { (void)(growthDirection(std::vector<Vec3>{Vec3::UnitX(), Vec3::Zero()})); }, galm::ErrorKind::Internal);
}

// ---- growth-curve nodes ---------------------------------------------------------------

attrib::LayerStack geometricStack() {
  attrib::LayerParams p;
  p.first = 0.01;
  p.ratio = 1.2;
  p.count = 5;
  return attrib::resolveLayers(p);
}

TEST(GrowthCurve, StraightNodesAtGeometricHeights) {
  const attrib::LayerStack stack = geometricStack();
  ASSERT_EQ(stack.count, 5);
  const Vec3 base(1, 2, 3);
  // Not unit on purpose: the direction is normalised to (0, 0.6, 0.8).
  const std::vector<Vec3> nodes = placeStraightNodes(base, Vec3(0, 3, 4), stack);
  ASSERT_EQ(nodes.size(), 6u);
  // h_k = 0.01 (1 + 1.2 + ... + 1.2^k): 0.01, 0.022, 0.0364, 0.05368, 0.074416.
  const double heights[5] = {0.01, 0.022, 0.0364, 0.05368, 0.074416};
  expectVecNear(nodes[0], base, 0.0);
  for (int k = 0; k < 5; ++k) {
    expectVecNear(nodes[k + 1], base + heights[k] * Vec3(0, 0.6, 0.8), 1e-15);
    EXPECT_NEAR((nodes[k + 1] - base).norm(), heights[k], 1e-15);
  }
  // Layer thicknesses along the curve grow by the ratio.
  for (int k = 1; k < 5; ++k)
    EXPECT_NEAR((nodes[k + 1] - nodes[k]).norm() / (nodes[k] - nodes[k - 1]).norm(), 1.2,
                1e-12);
  galm::testing::expectErrorOfKind(
      [&] { (void)(placeStraightNodes(base, Vec3::Zero(), stack)); }, galm::ErrorKind::Internal);
}

TEST(GrowthCurve, InteriorCurveClassification) {
  const attrib::LayerStack stack = geometricStack();
  const mesh::Entity v{mesh::Topo::Vertex, 7};
  const EntityId face{2, 4}, region{3, 0};
  const GrowthCurve curve =
      makeInteriorGrowthCurve(v, Vec3::Zero(), face, 2, Vec3::UnitZ(), stack, region);
  EXPECT_EQ(curve.base, v);
  EXPECT_EQ(curve.subset, 2);
  EXPECT_EQ(curve.layerCount(), 5);
  ASSERT_EQ(curve.classification.size(), 6u);
  EXPECT_EQ(curve.classification[0], face);
  for (int k = 1; k < 6; ++k) EXPECT_EQ(curve.classification[k], region);
  EXPECT_TRUE(curve.isInterior());
  EXPECT_FALSE(curve.isBoundary());
  expectVecNear(curve.span(), Vec3(0, 0, 0.074416), 1e-15);
  galm::testing::expectErrorOfKind(
      [&] { (void)(makeInteriorGrowthCurve(v, Vec3::Zero(), face, 0, Vec3::UnitZ(), stack, EntityId{2, 1})); }, galm::ErrorKind::Internal);
}

}  // namespace
}  // namespace galm::layers
