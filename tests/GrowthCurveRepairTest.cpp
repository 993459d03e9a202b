// Validity repair of growth curves (thesis ch. 6): adjacency (6.1), smoothing (6.3.1),
// shrinking with neighbour gradation (6.4.1, Fig. 6.7) and pruning (6.5), on small
// hand-built layered surfaces. Every scenario ends with every prism valid by checkPrism.
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <numbers>
#include <vector>

#include "attrib/SpacingLaws.h"
#include "layers/GrowthCurve.h"
#include "layers/GrowthCurveRepair.h"
#include "layers/GrowthDirection.h"
#include "layers/PrismTemplates.h"
#include "ExpectError.h"

namespace galm::layers {
namespace {

// A layered surface z = f(x, y) over an nx x ny grid of unit spacing: curves along the
// most visible direction of their faces' normals, triangles counter-clockwise from above.
struct Surface {
  std::vector<GrowthCurve> curves;
  LayeredTriangles topo;
  int nx = 0, ny = 0;
  int id(int i, int j) const { return j * nx + i; }
};

attrib::LayerStack geometricLayers(double first, double ratio, int count) {
  attrib::LayerParams p;
  p.first = first;
  p.ratio = ratio;
  p.count = count;
  return attrib::resolveLayers(p);
}

Surface makeSurface(int nx, int ny, const std::function<double(double, double)>& f,
                    const attrib::LayerStack& layers) {
  Surface s;
  s.nx = nx;
  s.ny = ny;
  std::vector<Vec3> pts;
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i) pts.emplace_back(i, j, f(i, j));
  std::vector<std::array<int, 3>> tris;
  for (int j = 0; j + 1 < ny; ++j)
    for (int i = 0; i + 1 < nx; ++i) {
      const int a = s.id(i, j), b = s.id(i + 1, j), c = s.id(i + 1, j + 1), d = s.id(i, j + 1);
      tris.push_back({a, b, c});
      tris.push_back({a, c, d});
    }
  std::vector<std::vector<Vec3>> normals(pts.size());
  for (const auto& t : tris) {
    const Vec3 n = (pts[t[1]] - pts[t[0]]).cross(pts[t[2]] - pts[t[0]]).normalized();
    for (int v : t) normals[v].push_back(n);
  }
  for (size_t v = 0; v < pts.size(); ++v) {
    const Vec3 d = growthDirection(normals[v]).direction;
    s.curves.push_back(makeInteriorGrowthCurve(mesh::Entity{mesh::Topo::Vertex, int(v)}, pts[v],
                                               EntityId{2, 0}, 0, d, layers, EntityId{3, 0}));
  }
  s.topo = makeLayeredTriangles(int(pts.size()), tris, normals);
  return s;
}

// Every prism of every triangle checked directly (independently of invalidPrisms).
int invalidByCheckPrism(const Surface& s) {
  int bad = 0;
  for (const auto& t : s.topo.triangles) {
    const std::array<int, 3> ids = {s.curves[t[0]].base.index, s.curves[t[1]].base.index,
                                    s.curves[t[2]].base.index};
    const int n = std::min({s.curves[t[0]].layerCount(), s.curves[t[1]].layerCount(),
                            s.curves[t[2]].layerCount()});
    for (int k = 0; k < n; ++k) {
      std::array<Vec3, 6> p;
      for (int a = 0; a < 3; ++a) {
        p[a] = s.curves[t[a]].nodes[k];
        p[a + 3] = s.curves[t[a]].nodes[k + 1];
      }
      if (!checkPrism(p, ids).valid) ++bad;
    }
  }
  return bad;
}

double height(const GrowthCurve& c) { return (c.nodes.back() - c.nodes.front()).norm(); }

// Adjacent curves of every pair sharing a triangle, and nothing else.
double rms(const Surface& s, int c) {
  double sum = 0;
  for (int j : s.topo.adjacent[c])
    sum += (s.curves[j].nodes[0] - s.curves[c].nodes[0]).squaredNorm();
  return std::sqrt(sum / double(s.topo.adjacent[c].size()));
}

TEST(GrowthCurveRepair, AdjacencyFromTriangles) {
  const Surface s = makeSurface(3, 3, [](double, double) { return 0.0; },
                                geometricLayers(0.1, 1.2, 3));
  // Centre vertex (1, 1) = curve 4: six neighbours on the diagonal split, not 0 nor 8.
  EXPECT_EQ(s.topo.adjacent[4], (std::vector<int>{0, 1, 3, 5, 7, 8}));
  EXPECT_EQ(s.topo.adjacent[2], (std::vector<int>{1, 5}));
  EXPECT_EQ(s.topo.trianglesOf[4].size(), 6u);
  galm::testing::expectErrorOfKind(
      [&] { (void)(makeLayeredTriangles(3, {{0, 1, 1}})); }, galm::ErrorKind::Internal);
  galm::testing::expectErrorOfKind(
      [&] { (void)(makeLayeredTriangles(3, {{0, 1, 3}})); }, galm::ErrorKind::Internal);
  // Fig. 6.7 with theta_max = 45 degrees: gamma T1 = T1 + L_e.
  EXPECT_DOUBLE_EQ(gradationBound(s.curves, s.topo, 2, 45.0), height(s.curves[2]) + 1.0);
}

// Fig. 6.2 crossover on a flat strip: one curve tilted 60 degrees across its neighbour.
// Smoothing alone fixes it, keeping every node's height.
TEST(GrowthCurveRepair, SmoothingFixesTiltedCrossover) {
  const attrib::LayerStack layers = geometricLayers(0.25, 1.5, 4);  // T = 2.03 > spacing
  Surface s = makeSurface(5, 4, [](double, double) { return 0.0; }, layers);
  const int tilted = s.id(2, 1);
  const Vec3 d(std::sin(std::numbers::pi / 3), 0, std::cos(std::numbers::pi / 3));
  s.curves[tilted].nodes = placeStraightNodes(s.curves[tilted].nodes[0], d, layers);
  ASSERT_GT(invalidByCheckPrism(s), 0);
  const RepairStats r = repairGrowthCurves(s.curves, s.topo);
  EXPECT_GT(r.invalidBefore, 0);
  EXPECT_EQ(r.invalidAfterSmoothing, 0);
  EXPECT_GT(r.smoothedCurves, 0);
  EXPECT_EQ(r.shrunkCurves, 0);
  EXPECT_EQ(r.prunedCurves, 0);
  EXPECT_EQ(r.remainingInvalid, 0);
  EXPECT_EQ(invalidByCheckPrism(s), 0);
  const std::vector<double> h = layers.heights();
  for (const GrowthCurve& c : s.curves) {
    ASSERT_EQ(c.layerCount(), 4);
    for (int k = 0; k < 4; ++k) EXPECT_NEAR((c.nodes[k + 1] - c.nodes[0]).norm(), h[k], 1e-12);
    EXPECT_GT(c.span().normalized().z(), 0.9);  // back near the normal, visible
  }
}

// 6.3.2: a boundary curve (5.6, its nodes on the face without layers y = 0 at the strip's
// edge) tilted across its neighbours within that face is smoothed by its boundary neighbours
// alone, so it stays on the face; the interior curves beside it lean into +y and would pull
// it off the face.
TEST(GrowthCurveRepair, SmoothingTurnsABoundaryCurveByItsBoundaryNeighboursOnly) {
  const attrib::LayerStack layers = geometricLayers(0.25, 1.5, 4);  // T = 2.03 > spacing
  Surface s = makeSurface(5, 4, [](double, double) { return 0.0; }, layers);
  const EntityId face{2, 7};
  const Vec3 lean = Vec3(0, 0.2, 1).normalized();
  for (int j = 0; j < s.ny; ++j)
    for (int i = 0; i < s.nx; ++i) {
      GrowthCurve& c = s.curves[size_t(s.id(i, j))];
      if (j == 0) {
        for (size_t k = 1; k < c.classification.size(); ++k) c.classification[k] = face;
      } else {
        c.nodes = placeStraightNodes(c.nodes[0], lean, layers);
      }
    }
  const int tilted = s.id(2, 0);
  ASSERT_TRUE(s.curves[size_t(tilted)].isBoundary());
  const Vec3 d(std::sin(std::numbers::pi / 3), 0, std::cos(std::numbers::pi / 3));
  s.curves[size_t(tilted)].nodes = placeStraightNodes(s.curves[size_t(tilted)].nodes[0], d, layers);
  ASSERT_GT(invalidByCheckPrism(s), 0);
  const SmoothingStats st = smoothGrowthCurves(s.curves, s.topo);
  EXPECT_GT(st.smoothedCurves, 0);
  EXPECT_EQ(st.invalidAfter, 0);
  EXPECT_EQ(invalidByCheckPrism(s), 0);
  for (int i = 0; i < s.nx; ++i) {
    const GrowthCurve& c = s.curves[size_t(s.id(i, 0))];
    for (const Vec3& p : c.nodes) EXPECT_NEAR(p.y(), 0.0, 1e-12) << "a boundary curve left its face";
  }
  EXPECT_GT(s.curves[size_t(tilted)].span().normalized().z(), 0.9);
}

// Two curves of a fan (a blend at one base vertex) whose neighbours elsewhere are the same
// pull each other with weight |e| = 0: undamped, both would turn to the same mean and their
// nodes coincide (which the volume fill cannot take). Each keeps its own direction in the
// mean, so they stay apart, each turned towards the neighbours' mean.
TEST(GrowthCurveRepair, SmoothingKeepsTheCurvesOfAFanApart) {
  const attrib::LayerStack layers = geometricLayers(0.1, 1.2, 3);
  const Vec3 up(0, 0, 1);
  const Vec3 dx = Vec3(-0.4, 0, 1).normalized(), dy = Vec3(0.4, 0, 1).normalized();
  auto curve = [&](int id, const Vec3& base, const Vec3& d) {
    return makeInteriorGrowthCurve(mesh::Entity{mesh::Topo::Vertex, id}, base, EntityId{2, 0}, 0, d, layers,
                                   EntityId{3, 0});
  };
  std::vector<GrowthCurve> curves = {curve(0, Vec3(0, 0, 0), up), curve(1, Vec3(1, 0, 0), dx),
                                     curve(1, Vec3(1, 0, 0), dy), curve(2, Vec3(2, 0, 0), up),
                                     curve(3, Vec3(1, 1, 0), up)};
  // X = 1 and Y = 2 at one base, both beside P = 0, Q = 3 and R = 4.
  const std::vector<std::vector<Vec3>> normals(5, std::vector<Vec3>{up});
  const LayeredTriangles topo =
      makeLayeredTriangles(5, {{0, 1, 4}, {1, 2, 4}, {2, 3, 4}, {0, 2, 1}, {1, 3, 2}}, normals);
  ASSERT_EQ(topo.adjacent[1], (std::vector<int>{0, 2, 3, 4}));
  ASSERT_EQ(topo.adjacent[2], (std::vector<int>{0, 1, 3, 4}));
  SmoothingOptions o;
  o.onlyNearInvalid = false;
  o.keepOnlyIfImproved = false;
  o.passes = 1;
  smoothGrowthCurves(curves, topo, o);
  const Vec3 x = curves[1].span().normalized(), y = curves[2].span().normalized();
  EXPECT_GT((x - y).norm(), 0.1) << "the fan's curves turned to one direction";
  EXPECT_GT(x.z(), dx.z());  // each turned towards the neighbours' mean (up)
  EXPECT_GT(y.z(), dy.z());
  EXPECT_LT(x.x(), 0);       // and kept its side of the fan
  EXPECT_GT(y.x(), 0);
}

// Smoothing never takes a direction a face use cannot see (6.3.1 step 4).
TEST(GrowthCurveRepair, SmoothingKeepsVisibility) {
  const attrib::LayerStack layers = geometricLayers(0.25, 1.5, 4);
  Surface s = makeSurface(5, 4, [](double, double) { return 0.0; }, layers);
  const int tilted = s.id(2, 1);
  const Vec3 d(std::sin(std::numbers::pi / 3), 0, std::cos(std::numbers::pi / 3));
  s.curves[tilted].nodes = placeStraightNodes(s.curves[tilted].nodes[0], d, layers);
  // Every other curve's normals demand its own (vertical) direction: nothing can move but
  // the tilted one, which may move freely.
  for (size_t c = 0; c < s.curves.size(); ++c)
    if (int(c) != tilted) s.topo.faceNormals[c] = {Vec3(0, 0, 1)};
  SmoothingOptions o;
  o.minVisibility = 0.9999999;
  const std::vector<GrowthCurve> before = s.curves;
  const SmoothingStats st = smoothGrowthCurves(s.curves, s.topo, o);
  EXPECT_EQ(st.smoothedCurves, 1);
  for (size_t c = 0; c < s.curves.size(); ++c)
    if (int(c) != tilted) {
      EXPECT_EQ(s.curves[c].nodes, before[c].nodes);
    }
  EXPECT_EQ(st.invalidAfter, 0);
  EXPECT_EQ(invalidByCheckPrism(s), 0);
}

// Concave V-notch (Fig. 6.2a): walls at slope 1.5 whose curves may only tilt ~25 degrees
// from their normals (strict visibility), so smoothing cannot fix the crossover; shrinking
// does, and the neighbours' heights follow the gradation of Fig. 6.7.
TEST(GrowthCurveRepair, ShrinkingFixesNotchWithGradation) {
  const attrib::LayerStack layers = geometricLayers(0.3, 1.3, 4);
  Surface s = makeSurface(5, 4, [](double x, double) { return 1.5 * std::abs(x - 2); }, layers);
  std::vector<double> before;
  for (const GrowthCurve& c : s.curves) before.push_back(height(c));
  RepairOptions o;
  o.smoothing.minVisibility = 0.9;
  o.shrinking.keepFirstLayer = false;  // the thesis' shrinking: every layer scaled
  const RepairStats r = repairGrowthCurves(s.curves, s.topo, o);
  EXPECT_GT(r.invalidBefore, 0);
  EXPECT_GT(r.invalidAfterSmoothing, 0);  // smoothing could not fix it
  EXPECT_EQ(r.invalidAfterShrinking, 0);  // shrinking did
  EXPECT_GT(r.shrunkCurves, 0);
  EXPECT_GT(r.gradedCurves, 0);           // some neighbours followed only by gradation
  EXPECT_EQ(r.prunedCurves, 0);
  EXPECT_EQ(r.remainingInvalid, 0);
  EXPECT_EQ(invalidByCheckPrism(s), 0);
  int lowered = 0;
  const double tan45 = 1.0;
  for (size_t i = 0; i < s.curves.size(); ++i) {
    const GrowthCurve& c = s.curves[i];
    ASSERT_EQ(c.layerCount(), 4);
    if (height(c) >= before[i] * (1 - 1e-12)) continue;
    ++lowered;
    // gamma = 1 + L_e tan(theta_max) / T1: no neighbour higher than gamma T1.
    const double gamma = 1 + rms(s, int(i)) * tan45 / height(c);
    for (int j : s.topo.adjacent[i]) EXPECT_LE(height(s.curves[j]), gamma * height(c) * (1 + 1e-9));
    // Shrunk by 0.75^a: same direction, layer ratios kept, never below the minimum.
    const double scale = height(c) / before[i];
    EXPECT_GE(scale, std::pow(0.75, 15) * (1 - 1e-9));
    EXPECT_NEAR(c.layers.total, layers.total * scale, 1e-9);
    EXPECT_NEAR(c.layers.thickness[1] / c.layers.thickness[0], 1.3, 1e-9);
  }
  EXPECT_EQ(lowered, r.shrunkCurves);
}

// The same notch with galm's default: at each attempt's height, thinning the upper layers
// is tried before scaling, so curves that thinning fixed keep their first height and count,
// and no curve is lower than with scaling alone.
TEST(GrowthCurveRepair, ShrinkingKeepsTheFirstLayerWhereThinningFixes) {
  const attrib::LayerStack layers = geometricLayers(0.3, 1.3, 4);
  Surface scaled = makeSurface(5, 4, [](double x, double) { return 1.5 * std::abs(x - 2); }, layers);
  Surface s = scaled;
  RepairOptions o;
  o.smoothing.minVisibility = 0.9;
  o.shrinking.keepFirstLayer = false;
  repairGrowthCurves(scaled.curves, scaled.topo, o);
  o.shrinking.keepFirstLayer = true;
  const RepairStats r = repairGrowthCurves(s.curves, s.topo, o);
  EXPECT_EQ(r.remainingInvalid, 0);
  EXPECT_EQ(invalidByCheckPrism(s), 0);
  int thinned = 0;
  for (size_t i = 0; i < s.curves.size(); ++i) {
    const GrowthCurve& c = s.curves[i];
    ASSERT_EQ(c.layerCount(), 4);
    EXPECT_GE(height(c), height(scaled.curves[i]) * (1 - 1e-9)) << "curve " << i;
    if (height(c) < layers.total * (1 - 1e-9) &&
        std::abs(c.layers.thickness[0] - 0.3) < 1e-9)
      ++thinned;  // lowered, first height kept
  }
  EXPECT_GT(thinned, 0);
}

// A steeper notch with a minimum layer thickness that forbids shrinking (6.4.1): only
// pruning helps; layer counts of neighbours end within one level of each other.
TEST(GrowthCurveRepair, PruningWhenShrinkingIsNotAllowed) {
  const attrib::LayerStack layers = geometricLayers(0.3, 1.3, 4);
  Surface s = makeSurface(5, 4, [](double x, double) { return 3.0 * std::abs(x - 2); }, layers);
  RepairOptions o;
  o.smoothing.minVisibility = 0.9;
  o.shrinking.minLayerThickness = 0.8 * 0.3;  // 75% of the first layer is too thin
  const RepairStats r = repairGrowthCurves(s.curves, s.topo, o);
  EXPECT_GT(r.invalidBefore, 0);
  EXPECT_GT(r.invalidAfterShrinking, 0);
  EXPECT_EQ(r.shrunkCurves, 0);
  EXPECT_GT(r.prunedCurves, 0);
  EXPECT_GT(r.removedLayers, 0);
  EXPECT_EQ(r.remainingInvalid, 0);
  EXPECT_EQ(invalidByCheckPrism(s), 0);
  int full = 0;
  for (size_t i = 0; i < s.curves.size(); ++i) {
    const GrowthCurve& c = s.curves[i];
    EXPECT_EQ(c.nodes.size(), c.classification.size());
    EXPECT_EQ(c.layers.count, c.layerCount());
    EXPECT_EQ(int(c.layers.thickness.size()), c.layerCount());
    if (c.layerCount() == 4) ++full;
    for (int j : s.topo.adjacent[i])
      EXPECT_LE(std::abs(c.layerCount() - s.curves[j].layerCount()), 1) << i << " " << j;
  }
  EXPECT_GT(full, 0);  // pruning stayed local
}

// Pruning down to zero layers when even the first layer is invalid.
TEST(GrowthCurveRepair, PruningDownToZeroLayers) {
  const attrib::LayerStack layers = geometricLayers(0.25, 1.5, 3);
  Surface s = makeSurface(4, 3, [](double, double) { return 0.0; }, layers);
  // Curve (1, 1) pointing almost flat along +x: its first prisms are already inverted.
  const int bad = s.id(1, 1);
  s.curves[bad].nodes = placeStraightNodes(s.curves[bad].nodes[0], Vec3(1, 0, -0.2), layers);
  ASSERT_GT(invalidByCheckPrism(s), 0);
  const PruneStats p = pruneGrowthCurves(s.curves, s.topo);
  EXPECT_EQ(s.curves[bad].layerCount(), 0);
  EXPECT_GT(p.zeroLayerCurves, 0);
  EXPECT_EQ(p.invalidAfter, 0);
  EXPECT_EQ(invalidByCheckPrism(s), 0);
  for (size_t i = 0; i < s.curves.size(); ++i)
    for (int j : s.topo.adjacent[i])
      EXPECT_LE(std::abs(s.curves[i].layerCount() - s.curves[j].layerCount()), 1);
}

// Pruning with a slope (PruneOptions::maxSlopeDeg): the neighbours of a curve cut to
// nothing keep the layers whose tops lie under 45 degrees from it (at the unit spacing,
// tops 0.25 and 0.625 under 1 on the axes, and 1.1875 too under 1.41 on the diagonals),
// where the thesis' rule keeps one; and only the curves allowed to.
TEST(GrowthCurveRepair, PruningWithASlopeKeepsTheLayersUnderIt) {
  const attrib::LayerStack layers = geometricLayers(0.25, 1.5, 3);
  for (bool allowed : {true, false}) {
    Surface s = makeSurface(4, 3, [](double, double) { return 0.0; }, layers);
    ASSERT_EQ(invalidByCheckPrism(s), 0);
    const int cut = s.id(1, 1);
    truncateGrowthCurve(s.curves[cut], 0);
    PruneOptions o;
    o.maxSlopeDeg = 45;
    const std::vector<char> slopeAllowed(s.curves.size(), allowed ? 1 : 0);
    o.slopeAllowed = &slopeAllowed;
    pruneAround(s.curves, s.topo, {cut}, o);
    EXPECT_EQ(invalidByCheckPrism(s), 0);
    for (int j : s.topo.adjacent[cut]) {
      const double d = (s.curves[j].nodes[0] - s.curves[cut].nodes[0]).norm();
      const int fits = d > 1.2 ? 3 : 2;
      EXPECT_EQ(s.curves[j].layerCount(), allowed ? fits : 1) << "neighbour at distance " << d;
    }
  }
}

// A valid convex surface is left bit-identical by the whole repair.
TEST(GrowthCurveRepair, ValidConfigurationUntouched) {
  Surface s = makeSurface(5, 5, [](double x, double y) { return -0.1 * ((x - 2) * (x - 2) + y); },
                          geometricLayers(0.02, 1.2, 5));
  ASSERT_EQ(invalidByCheckPrism(s), 0);
  const std::vector<GrowthCurve> before = s.curves;
  const RepairStats r = repairGrowthCurves(s.curves, s.topo);
  EXPECT_EQ(r.invalidBefore, 0);
  EXPECT_EQ(r.smoothedCurves + r.shrunkCurves + r.prunedCurves, 0);
  for (size_t i = 0; i < s.curves.size(); ++i) {
    EXPECT_EQ(s.curves[i].nodes, before[i].nodes);
    EXPECT_EQ(s.curves[i].layers.thickness, before[i].layers.thickness);
    EXPECT_EQ(s.curves[i].layers.total, before[i].layers.total);
  }
  // Smoothing and shrinking called on their own also leave it alone.
  smoothGrowthCurves(s.curves, s.topo);
  shrinkGrowthCurves(s.curves, s.topo);
  pruneGrowthCurves(s.curves, s.topo);
  for (size_t i = 0; i < s.curves.size(); ++i) EXPECT_EQ(s.curves[i].nodes, before[i].nodes);
  EXPECT_EQ(invalidByCheckPrism(s), 0);
}

}  // namespace
}  // namespace galm::layers
