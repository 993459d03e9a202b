// A model cut by ruled faces inside its region (model/Split.h), on models built in code:
// an I-section cut where its web meets its flanges (two edge pairs), and an L-bracket cut
// where its leg's inner face ends, onto the image of that edge on the face across.

#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <set>

#include "common/Error.h"
#include "model/Construct.h"
#include "model/Split.h"

using namespace galm;

namespace {

// The model edge whose centroid is p (within 1e-9), or -1.
int edgeAt(const model::Model& m, const Vec3& p) {
  for (int e = 0; e < m.count(1); ++e)
    if ((m.centroid({1, e}) - p).norm() < 1e-9) return e;
  return -1;
}

}  // namespace

// The I-section (flanges 3 wide and 1 thick, web 0.3 thick and 2 high, 3 long): the ruled
// faces between the web's two sides at each flange make 3 regions (two flanges, the web)
// from 1; the web's 2 cut faces lie inside the original region; each end cap is cut into 3
// pieces, all mapping back onto it; every original face keeps at least one piece and
// every region of the cut model comes from region 0.
TEST(SplitModel, AnISectionCutAtItsWebsEndsHasThreeRegionsMappedBack) {
  const model::Model m = model::makeFlangedWeb(3, 1, 0.3, 2, 3);
  const int bottomA = edgeAt(m, Vec3(0.15, 1.5, 1)), bottomB = edgeAt(m, Vec3(-0.15, 1.5, 1));
  const int topA = edgeAt(m, Vec3(0.15, 1.5, 3)), topB = edgeAt(m, Vec3(-0.15, 1.5, 3));
  ASSERT_GE(std::min({bottomA, bottomB, topA, topB}), 0);
  const model::SplitModel s =
      model::splitByRuledFaces(m, {{bottomA, bottomB, {}}, {topA, -1, {Vec3(-0.15, 0, 3), Vec3(-0.15, 3, 3)}}});
  EXPECT_EQ(s.model.count(3), 3);
  EXPECT_EQ(s.cutFaces, 2);
  EXPECT_TRUE(s.skipped.empty());
  for (int r = 0; r < s.model.count(3); ++r) EXPECT_EQ(s.origin[3][size_t(r)], (EntityId{3, 0}));
  std::map<int, int> piecesOf;  // original face -> pieces
  int interior = 0;
  for (int f = 0; f < s.model.count(2); ++f) {
    const EntityId o = s.origin[2][size_t(f)];
    ASSERT_TRUE(o.valid()) << "face " << f;
    if (o.dim == 3) {
      ++interior;
      // A cut face separates two regions of the cut model.
      const auto below = s.model.regionOf({f, -1}), above = s.model.regionOf({f, +1});
      ASSERT_TRUE(below && above);
      EXPECT_NE(*below, *above);
      EXPECT_NEAR(s.model.measure({2, f}), 0.3 * 3, 1e-9);
      continue;
    }
    EXPECT_EQ(o.dim, 2);
    ++piecesOf[o.tag];
  }
  EXPECT_EQ(interior, 2);
  EXPECT_EQ(int(piecesOf.size()), m.count(2));  // every face has a piece
  int caps = 0;
  for (int f = 0; f < m.count(2); ++f)
    if (std::abs(m.centroid({2, f}).y()) < 1e-9 || std::abs(m.centroid({2, f}).y() - 3) < 1e-9) {
      EXPECT_EQ(piecesOf[f], 3) << "cap " << f;
      ++caps;
    }
  EXPECT_EQ(caps, 2);
  // The cut faces' edges on the caps lie on the caps; their edges along the web are the
  // web's own edges.
  for (int e = 0; e < s.model.count(1); ++e) {
    const EntityId o = s.origin[1][size_t(e)];
    ASSERT_TRUE(o.valid()) << "edge " << e;
    EXPECT_LE(o.dim, 2);  // no edge lies inside the region: every cut reaches the boundary
  }
}

// An L-bracket's leg ends at the fillet on its inner side; its outer face runs on down the
// base. The cut along the image of the inner edge on the outer face splits that face in
// two, and makes the leg a region of its own.
TEST(SplitModel, AnLBracketCutOntoItsOuterFaceSplitsThatFace) {
  const model::Model m = model::makeFilletedLBracket(2.5, 1, 0.3, 2, 0.3, 2);
  const int inner = edgeAt(m, Vec3(0.3, 1, 1.3));  // the leg's inner face at the fillet
  ASSERT_GE(inner, 0);
  int outer = -1;  // the face x = 0
  for (int f = 0; f < m.count(2); ++f)
    if (std::abs(m.centroid({2, f}).x()) < 1e-9) outer = f;
  ASSERT_GE(outer, 0);
  const model::SplitModel s =
      model::splitByRuledFaces(m, {{inner, -1, {Vec3(0, 0, 1.3), Vec3(0, 1, 1.3), Vec3(0, 2, 1.3)}}});
  EXPECT_EQ(s.model.count(3), 2);
  EXPECT_EQ(s.cutFaces, 1);
  int outerPieces = 0;
  double area = 0;
  for (int f = 0; f < s.model.count(2); ++f)
    if (s.origin[2][size_t(f)] == EntityId{2, outer}) {
      ++outerPieces;
      area += s.model.measure({2, f});
    }
  EXPECT_EQ(outerPieces, 2);
  EXPECT_NEAR(area, m.measure({2, outer}), 1e-9);
}

// A cut that closes off no part adds no region: an error that says so.
TEST(SplitModel, ACutThatClosesOffNoPartIsAnError) {
  const model::Model m = model::makeFlangedWeb(3, 1, 0.3, 2, 3);
  const int bottomA = edgeAt(m, Vec3(0.15, 1.5, 1));
  ASSERT_GE(bottomA, 0);
  // From the web's edge to a line halfway across the web and short of the caps.
  try {
    model::splitByRuledFaces(m, {{bottomA, -1, {Vec3(0, 1, 1.5), Vec3(0, 2, 1.5)}}});
    ADD_FAILURE() << "no error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("close off no part"), std::string::npos) << e.what();
  }
}
