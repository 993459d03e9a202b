// The fold search of the collision repair (LayerCollisionRepair.h, foldedFacePairs): exposed
// faces that meet across an edge at a small angle through the cavity leave the fill a wedge
// it can only fill with a sliver; flat valleys, ridges and wide angles are no folds.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <vector>

#include "layers/LayerCollisionRepair.h"

using namespace galm;
using namespace galm::layers;

namespace {

// The cavity side of these faces: right-hand normals. The common edge runs from node 0 at
// the origin to node 1 at (0, 1, 0); a face's normal turns towards larger angles (at()), a
// flipped face's towards smaller ones.
CheckedTriangle face(const Vec3& third, int thirdNode, bool flip = false) {
  CheckedTriangle t;
  t.points = {Vec3(0, 0, 0), Vec3(0, 1, 0), third};
  t.nodes = {0, 1, thirdNode};
  if (flip) std::swap(t.points[0], t.points[1]), std::swap(t.nodes[0], t.nodes[1]);
  t.oriented = true;
  return t;
}

// A third corner at angle `deg` around the edge from +x, turning towards -z, in the plane
// y = 0.5.
Vec3 at(double deg) {
  const double r = deg * std::numbers::pi / 180.0;
  return Vec3(std::cos(r), 0.5, -std::sin(r));
}

std::vector<std::pair<int, int>> folds(const std::vector<CheckedTriangle>& faces, double maxDeg = 10.0) {
  return foldedFacePairs(int(faces.size()), [&](int i) -> const CheckedTriangle& { return faces[size_t(i)]; },
                         std::vector<char>(faces.size(), 1), maxDeg);
}

}  // namespace

// Face 0 lies in z = 0 with its normal down (-z, towards larger angles). A second face at 4
// degrees, facing back (flipped), closes a 4-degree wedge of cavity in front of both.
TEST(FoldedFaces, TwoFacesFoldedAtFourDegreesAreAFold) {
  const std::vector<CheckedTriangle> f = {face(at(0), 2), face(at(4), 3, true)};
  ASSERT_LT((f[0].points[1] - f[0].points[0]).cross(f[0].points[2] - f[0].points[0]).z(), 0);
  const auto p = folds(f);
  ASSERT_EQ(p.size(), 2u);  // each face is the other's next page
  EXPECT_EQ(p[0], (std::pair{0, 1}));
  EXPECT_EQ(p[1], (std::pair{1, 0}));
}

// A shallow valley (176 degrees through the cavity), a flat continuation (180), a ridge
// (200) and a right angle leave no thin wedge.
TEST(FoldedFaces, ValleysFlatsAndRidgesAreNoFolds) {
  for (double deg : {176.0, 180.0, 200.0, 90.0})
    EXPECT_TRUE(folds({face(at(0), 2), face(at(deg), 3, true)}).empty()) << deg << " degrees";
}

// At a blend's collapsed corner several faces share the edge: only the two pages that face
// each other across a thin wedge are a fold, whatever the other pages do.
TEST(FoldedFaces, OnABookOfPagesOnlyTheThinWedgeFolds) {
  // Pages at 0 (normal +z side), 3 (facing back), 120 and 240 degrees.
  const std::vector<CheckedTriangle> f = {face(at(0), 2), face(at(3), 3, true), face(at(120), 4),
                                          face(at(240), 5, true)};
  const auto p = folds(f);
  ASSERT_EQ(p.size(), 2u);
  EXPECT_EQ(p[0], (std::pair{0, 1}));
  EXPECT_EQ(p[1], (std::pair{1, 0}));
}

// A bound on the turn: the same 4-degree wedge is no fold under a bound of 3 degrees, and
// inactive faces are left out.
TEST(FoldedFaces, TheBoundAndInactiveFacesCount) {
  const std::vector<CheckedTriangle> f = {face(at(0), 2), face(at(4), 3, true)};
  EXPECT_TRUE(folds(f, 3.0).empty());
  EXPECT_TRUE(foldedFacePairs(2, [&](int i) -> const CheckedTriangle& { return f[size_t(i)]; }, {1, 0}, 10.0)
                  .empty());
}
