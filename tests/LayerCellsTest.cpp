// Small exact tests of the layer cells (LayerCells.h): one rule gives prisms, transitions
// (7.8) and blend cells (7.9) with conforming faces and positive tets.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <set>
#include <vector>

#include "common/Predicates.h"
#include "layers/GrowthCurve.h"
#include "layers/LayerCells.h"
#include "layers/LayerConstructs.h"
#include "mesh/Quality.h"

using namespace galm;
using namespace galm::layers;

namespace {

// A straight curve at base vertex `vertex` (point p) with the given heights along d.
GrowthCurve curve(int vertex, const Vec3& p, const Vec3& d, std::vector<double> heights) {
  GrowthCurve c;
  c.base = mesh::Entity{mesh::Topo::Vertex, vertex};
  c.nodes.push_back(p);
  for (double h : heights) c.nodes.push_back(p + h * d.normalized());
  c.classification.assign(c.nodes.size(), EntityId{3, 0});
  c.layers.count = int(heights.size());
  return c;
}

double cellVolume(const std::vector<CellTet>& tets) {
  double v = 0;
  for (const CellTet& t : tets) v += tetVolume(t.points[0], t.points[1], t.points[2], t.points[3]);
  return v;
}

const Vec3 kUp(0, 0, 1);

}  // namespace

TEST(LayerCells, RightPrismIsThreePositiveTets) {
  std::vector<GrowthCurve> c = {curve(0, {0, 0, 0}, kUp, {1, 2}), curve(1, {1, 0, 0}, kUp, {1, 2}),
                                curve(2, {0, 1, 0}, kUp, {1, 2})};
  for (int l = 0; l < 2; ++l) {
    const auto tets = cellTets(c, {0, 1, 2}, l);
    ASSERT_EQ(tets.size(), 3u);
    for (const CellTet& t : tets)
      EXPECT_GT(orient3d(t.points[0], t.points[1], t.points[2], t.points[3]), 0);
    EXPECT_NEAR(cellVolume(tets), 0.5, 1e-12);
    EXPECT_TRUE(isFullPrism(c, {0, 1, 2}, l));
    EXPECT_TRUE(checkCell(c, {0, 1, 2}, l).valid);
  }
  EXPECT_EQ(cellCount(c, {0, 1, 2}), 2);
}

// Type II (one short curve): a pyramid of two tets; Type I (two short curves): one tet.
TEST(LayerCells, TransitionsOverSeveralLevels) {
  std::vector<GrowthCurve> c = {curve(0, {0, 0, 0}, kUp, {1}), curve(1, {1, 0, 0}, kUp, {1, 2, 3}),
                                curve(2, {0, 1, 0}, kUp, {1, 2, 3, 4})};
  const std::array<int, 3> t = {0, 1, 2};
  EXPECT_EQ(cellCount(c, t), 4);
  EXPECT_EQ(cellTets(c, t, 0).size(), 3u);
  EXPECT_EQ(cellTets(c, t, 1).size(), 2u);  // Type II
  EXPECT_EQ(cellTets(c, t, 2).size(), 2u);
  EXPECT_EQ(cellTets(c, t, 3).size(), 1u);  // Type I
  double total = 0;
  for (int l = 0; l < 4; ++l) {
    EXPECT_TRUE(checkCell(c, t, l).valid) << "layer " << l;
    EXPECT_FALSE(l > 0 && isFullPrism(c, t, l));
    total += cellVolume(cellTets(c, t, l));
  }
  // The column is the solid under the plane through the three tops (0,0,1) (1,0,3) (0,1,4).
  EXPECT_NEAR(total, 0.5 * (1 + 3 + 4) / 3.0, 1e-12);
  const ColumnTop top = columnTop(c, t);
  EXPECT_FALSE(top.degenerate);
  EXPECT_EQ(top.keys[0], (NodeKey{0, 1}));
  EXPECT_EQ(top.keys[2], (NodeKey{2, 4}));
}

// A fixed edge blend (Fig. 7.12) at a convex 90-degree edge along y: two curves at each
// end, the strip split into two curve triangles. The first cell is the thesis' prism, the
// one above its hexahedron; together they fill the quarter-cylinder-like wedge exactly.
TEST(LayerCells, EdgeBlendFillsTheWedge) {
  const Vec3 x(1, 0, 0), z(0, 0, 1);
  // Vertex 0 at y = 0 and vertex 1 at y = 1; curves 0,1 at vertex 0; 2,3 at vertex 1.
  std::vector<GrowthCurve> c = {curve(0, {0, 0, 0}, z, {1, 2}), curve(0, {0, 0, 0}, x, {1, 2}),
                                curve(1, {0, 1, 0}, z, {1, 2}), curve(1, {0, 1, 0}, x, {1, 2})};
  // The strip (u_a, w_a, w_b, u_b) with u = the z-facing curves: counter-clockwise seen
  // from outside the edge.
  const std::array<int, 3> t1 = {0, 1, 2}, t2 = {1, 3, 2};
  double volume = 0;
  std::set<std::array<NodeKey, 3>> faces;
  for (const auto& t : {t1, t2})
    for (int l = 0; l < 2; ++l) {
      const auto tets = cellTets(c, t, l);
      EXPECT_FALSE(tets.empty());
      EXPECT_TRUE(checkCell(c, t, l).valid) << "layer " << l;
      volume += cellVolume(tets);
    }
  // The wedge between the z and x stacks over 0 <= y <= 1: a quarter of the square [0,2]^2
  // cut by the x-z diagonal... exactly the right triangle (0,0) (2,0) (0,2) times 1.
  EXPECT_NEAR(volume, 2.0, 1e-12);
  EXPECT_EQ(cellTets(c, t1, 0).size() + cellTets(c, t2, 0).size(), 3u);  // the prism
}

// A vertex blend (three curves at one vertex): one tet, then prisms.
TEST(LayerCells, VertexBlendStartsWithOneTet) {
  std::vector<GrowthCurve> c = {curve(0, {0, 0, 0}, {1, 0, 0}, {1, 2}),
                                curve(0, {0, 0, 0}, {0, 1, 0}, {1, 2}),
                                curve(0, {0, 0, 0}, {0, 0, 1}, {1, 2})};
  const std::array<int, 3> t = {0, 1, 2};
  ASSERT_EQ(cellTets(c, t, 0).size(), 1u);
  EXPECT_NEAR(cellVolume(cellTets(c, t, 0)), 1.0 / 6.0, 1e-12);
  EXPECT_EQ(cellTets(c, t, 1).size(), 3u);
  EXPECT_NEAR(cellVolume(cellTets(c, t, 1)), 8.0 / 6.0 - 1.0 / 6.0, 1e-12);
  EXPECT_TRUE(checkCell(c, t, 0).valid);
  EXPECT_TRUE(checkCell(c, t, 1).valid);
}

// An edge blend's cell at a wing's tip (a convex edge of about 90 degrees, the numbers of
// LayerJunction.WingStubOnASymmetryPlane): two curves of vertex A's fan, the tip's normal
// (made first, index 0) and the fan's last step 7.5 degrees from it (made with the blends,
// index 2), and the neighbouring vertex B's curve 11 degrees from the normal (index 1). By
// curve index B's curve would sit between the fan's two and set the quads' diagonals
// crosswise: cell 1 then splits into a 176-degree sliver. The vertex-ID order keeps a
// vertex's curves together, whichever of A and B comes first, and every cell is valid.
TEST(LayerCells, ABlendCellOrdersItsLoneCurveOutsideTheFan) {
  const Vec3 a(0.349863, -0.4, 0.0198844), b(0.339838, -0.4, 0.0210857);
  const std::vector<double> heights = {0.01, 0.022, 0.0364, 0.05368, 0.074416};  // ratio 1.2
  for (const auto& [vertexA, vertexB] : {std::pair{5, 4}, std::pair{4, 5}}) {
    std::vector<GrowthCurve> c = {curve(vertexA, a, {0, 1, 0}, heights),
                                  curve(vertexB, b, {0.0230985, 0.980784, 0.193724}, heights),
                                  curve(vertexA, a, {0.0156263, 0.991443, 0.129605}, heights)};
    const std::array<int, 3> t = {2, 0, 1};
    for (int l = 0; l < 5; ++l) {
      const PrismCheck check = checkCell(c, t, l);
      EXPECT_TRUE(check.valid) << "A " << vertexA << ", B " << vertexB << ", cell " << l << ": "
                               << check.maxDihedralDeg << " degrees";
    }
  }
}

// Curves without layers at a shared vertex are one node: a blend between them vanishes.
TEST(LayerCells, CurvesWithoutLayersAreOneNode) {
  std::vector<GrowthCurve> c = {curve(0, {0, 0, 0}, {0, 0, 1}, {}), curve(0, {0, 0, 0}, {1, 0, 0}, {}),
                                curve(1, {0, 1, 0}, {0, 0, 1}, {1})};
  EXPECT_EQ(nodeKeyOf(c, 0, 0), nodeKeyOf(c, 1, 0));
  EXPECT_EQ(nodeKeyOf(c, 0, 3), (NodeKey{-1, 0}));
  EXPECT_TRUE(columnTop(c, {0, 1, 2}).degenerate);
  EXPECT_TRUE(cellTets(c, {0, 1, 2}, 0).empty());
}

// An inverted cell is reported invalid.
TEST(LayerCells, CrossedCurvesAreInvalid) {
  std::vector<GrowthCurve> c = {curve(0, {0, 0, 0}, {2, 0, 1}, {1}), curve(1, {1, 0, 0}, {-2, 0, 1}, {1}),
                                curve(2, {0, 1, 0}, kUp, {1})};
  EXPECT_FALSE(checkCell(c, {0, 1, 2}, 0).valid);
}

// Ear clipping of the curve polygon of a vertex blend.
TEST(LayerCells, CurvePolygonTriangulation) {
  std::vector<Vec3> d = {Vec3(1, 0, 0.2).normalized(), Vec3(0, 1, 0.2).normalized(),
                         Vec3(-1, 0, 0.2).normalized(), Vec3(0, -1, 0.2).normalized()};
  const auto tris = triangulateCurvePolygon({0, 1, 2, 3}, d);
  ASSERT_EQ(tris.size(), 2u);
  for (const auto& t : tris) EXPECT_GT(d[t[0]].dot(d[t[1]].cross(d[t[2]])), 0);
  // Clockwise: no ear.
  EXPECT_TRUE(triangulateCurvePolygon({3, 2, 1, 0}, d).size() < 2);
}

// The vertex blend where the wing stub's trailing edge meets its symmetry plane (the growth
// directions galm made there): two chains on great circles, the trailing edge's fan (from
// 242 through 1505..1509 to 243) and the plane's (240, 2492, 2493, 241). Directions a few
// units in the last place off, as the same part in other units gives them, triangulate the
// same, and without a flat triangle (round-off had chosen between ears tied in openness, and
// between a direction on an ear's side being in it or not).
TEST(LayerCells, CurvePolygonTriangulationIgnoresRoundOff) {
  const std::vector<Vec3> at = {
      {-0.75504881501607146, -0.31435826249893956, 0.57539566364500383},    // 243
      {-0.87097054135187657, -0.16115025825297991, 0.46415612714066073},    // 2481
      {-0.94396668167224218, 0, 0.33004076095642476},                       // 240
      {-0.99372162846723588, 0, 0.1118808523225702},                        // 2492
      {-0.99372162846723466, 0, -0.11188085232258221},                      // 2493
      {-0.94396668167223818, 0, -0.33004076095643614},                      // 241
      {-0.87097054135186902, -0.16115025825300014, -0.46415612714066778},   // 3440
      {-0.75504881501605559, -0.31435826249897797, -0.57539566364500339},   // 242
      {-0.84713915145413554, -0.35269930426989743, -0.39743988078839987},   // 1505
      {-0.90397246606547443, -0.37636137972510003, -0.20294307686374505},   // 1506
      {-0.92318341732347808, -0.3843596986924423, 2.7755575615628948e-16},  // 1507
      {-0.90397246606547987, -0.37636137972508649, 0.2029430768637456},     // 1508
      {-0.84713915145414631, -0.35269930426987084, 0.39743988078840053}};   // 1509
  std::vector<int> polygon;
  for (int i = 0; i < int(at.size()); ++i) polygon.push_back(i);
  const auto reference = triangulateCurvePolygon(polygon, at);
  ASSERT_EQ(reference.size(), at.size() - 2);
  unsigned seed = 12345;
  for (int trial = 0; trial < 40; ++trial) {
    std::vector<Vec3> d = at;
    for (Vec3& x : d)
      for (int k = 0; k < 3; ++k) {
        seed = seed * 1103515245u + 12345u;
        const int ulps = int((seed >> 16) % 9) - 4;  // -4 .. 4 units in the last place
        x[k] *= 1 + ulps * std::numeric_limits<double>::epsilon();
      }
    const auto tris = triangulateCurvePolygon(polygon, d);
    EXPECT_EQ(tris, reference) << "trial " << trial;
    for (const auto& t : tris)
      EXPECT_GT(d[t[0]].dot(d[t[1]].cross(d[t[2]])), 1e-3) << "trial " << trial << ": " << t[0] << " " << t[1] << " " << t[2];
  }
}

// cellTetKeys (the bulk build's heap-free form) gives cellTets' keys in cellTets' order, for
// prisms, both transition types, a blend's fan (two curves of one vertex) and collapsed
// cells alike.
TEST(LayerCells, CellTetKeysAreCellTetsKeys) {
  const Vec3 tilt = Vec3(1, 0, 1).normalized();
  std::vector<GrowthCurve> c = {curve(0, {0, 0, 0}, kUp, {1}),       curve(1, {1, 0, 0}, kUp, {1, 2, 3}),
                                curve(2, {0, 1, 0}, kUp, {1, 2, 3, 4}), curve(0, {0, 0, 0}, tilt, {1, 2}),
                                curve(3, {1, 1, 0}, kUp, {}),          curve(1, {1, 0, 0}, tilt, {0.5, 1})};
  const std::vector<std::array<int, 3>> columns = {{0, 1, 2}, {3, 1, 2}, {0, 3, 1}, {4, 1, 2}, {0, 5, 4}, {1, 5, 3}};
  int compared = 0;
  for (const auto& t : columns)
    for (int l = 0; l < cellCount(c, t) + 1; ++l) {
      const std::vector<CellTet> tets = cellTets(c, t, l);
      const CellTetKeys keys = cellTetKeys(c, t, l);
      ASSERT_EQ(size_t(keys.count), tets.size()) << "layer " << l;
      for (size_t i = 0; i < tets.size(); ++i) EXPECT_EQ(keys.tets[i], tets[i].keys) << "layer " << l << " tet " << i;
      compared += keys.count;
    }
  EXPECT_GT(compared, 20);
}
