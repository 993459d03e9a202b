// Layers that run into each other (thesis ch. 8, issue 5) on models built in code: two
// parallel plates closer than twice the layer thickness, a thin slot, a sphere near a
// wall, a concave pocket and two boxes near each other. In each the whole pipeline runs
// (runPipeline throws unless the mesh is valid against the model), and the cavity the
// layers left for the volume fill is checked pair by pair, by brute force, for faces that
// cross.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <memory>
#include <string>

#include "CavityCheck.h"
#include "attrib/AttributeSet.h"
#include "driver/Pipeline.h"
#include "layers/LayerReport.h"
#include "model/Construct.h"

using namespace galm;

namespace {

// Runs the pipeline with strict layers, checks the final cavity by brute force and
// returns the result.
driver::PipelineResult meshAndCheck(const model::Model& m, const std::string& yaml, double size,
                                    const layers::LayerOptions& layerOptions = {}) {
  driver::PipelineOptions opt;
  opt.layers = layerOptions;
  opt.strictLayers = true;
  opt.surface.size = size;
  opt.attributes = std::make_shared<const attrib::AttributeSet>(
      attrib::parseAttributes(yaml, "case.yaml", m));
  driver::PipelineResult r = driver::runPipeline(m, opt);  // throws if invalid
  EXPECT_TRUE(r.layerReport.has_value());
  if (r.layerReport && getenv("GALM_TEST_VERBOSE")) std::cout << layers::toText(*r.layerReport);
  const std::vector<cavitycheck::CavityTriangle> cavity = cavitycheck::cavityOf(r.mesh, r.layerOfTet);
  EXPECT_GT(cavity.size(), 100u);
  const auto crossings = cavitycheck::bruteForceCrossings(cavity);
  EXPECT_TRUE(crossings.empty()) << crossings.size() << " pairs of cavity faces cross, e.g. near "
                                 << cavity[crossings.front().first].p[0].transpose();
  return r;
}

// The report of the layered use of model face f (there is one per face in these cases).
const layers::FaceLayerReport* faceReport(const layers::LayerReport& report, int f) {
  for (const layers::FaceLayerReport& r : report.faces)
    if (r.use.face == f) return &r;
  return nullptr;
}

// The model face whose centroid is nearest p.
int faceNear(const model::Model& m, const Vec3& p) {
  int best = -1;
  double bestD = INFINITY;
  for (int f = 0; f < m.count(2); ++f) {
    const double d = (m.centroid(EntityId{2, f}) - p).norm();
    if (d < bestD) bestD = d, best = f;
  }
  return best;
}

}  // namespace

// The brute-force check itself, on triangles placed by hand: it must see what it is for.
TEST(CavityCheck, FindsCrossingsAndAllowsSharedCorners) {
  using cavitycheck::CavityTriangle;
  using cavitycheck::cavityTrianglesCross;
  const CavityTriangle flat{{Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0, 1, 0)}, {0, 1, 2}};
  const CavityTriangle piercing{{Vec3(0.2, 0.2, -1), Vec3(0.2, 0.2, 1), Vec3(0.3, 0.3, 1)},
                                {3, 4, 5}};
  const CavityTriangle above{{Vec3(0, 0, 0.1), Vec3(1, 0, 0.1), Vec3(0, 1, 0.1)}, {6, 7, 8}};
  EXPECT_TRUE(cavityTrianglesCross(flat, piercing));
  EXPECT_FALSE(cavityTrianglesCross(flat, above));
  // Coplanar and overlapping, no shared corner.
  const CavityTriangle overlap{{Vec3(0.1, 0.1, 0), Vec3(2, 0.1, 0), Vec3(0.1, 2, 0)}, {9, 10, 11}};
  EXPECT_TRUE(cavityTrianglesCross(flat, overlap));
  // Touching corner to face counts (closed sets).
  const CavityTriangle touching{{Vec3(0.2, 0.2, 0), Vec3(0.2, 0.2, 1), Vec3(0.3, 0.5, 1)},
                                {12, 13, 14}};
  EXPECT_TRUE(cavityTrianglesCross(flat, touching));
  // A shared edge: a neighbour across it is fine, a fold onto the triangle is not.
  const CavityTriangle neighbour{{Vec3(1, 0, 0), Vec3(0, 1, 0), Vec3(1, 1, 0.2)}, {1, 2, 15}};
  const CavityTriangle folded{{Vec3(1, 0, 0), Vec3(0, 1, 0), Vec3(0.2, 0.2, 0)}, {1, 2, 16}};
  EXPECT_FALSE(cavityTrianglesCross(flat, neighbour));
  EXPECT_TRUE(cavityTrianglesCross(flat, folded));
  // A shared corner: apart beyond it, or through the other.
  const CavityTriangle fan{{Vec3(0, 0, 0), Vec3(-1, 0, 0.5), Vec3(0, -1, 0.5)}, {0, 17, 18}};
  const CavityTriangle through{{Vec3(0, 0, 0), Vec3(0.5, 0.3, -1), Vec3(0.3, 0.5, 1)}, {0, 19, 20}};
  EXPECT_FALSE(cavityTrianglesCross(flat, fan));
  EXPECT_TRUE(cavityTrianglesCross(flat, through));
  // The same corners at the same points, but other vertices: a collision.
  const CavityTriangle copy{flat.p, {21, 22, 23}};
  EXPECT_TRUE(cavityTrianglesCross(flat, copy));
  EXPECT_EQ(cavitycheck::bruteForceCrossings({flat, above, piercing}).size(), 2u);
}

// Two parallel plates 0.1 apart (the faces z = 0 and z = 0.1 of a thin box), layers of
// 0.08 on every face: the plates' layers meet halfway, each at most 0.45 of the gap, with
// the first height and the count kept (the side walls' layers, in concave corners with the
// plates', too).
TEST(LayerCollisionCases, ParallelPlatesMeetHalfway) {
  const double gap = 0.1;
  const model::Model m = model::makeBox(Vec3(0, 0, 0), Vec3(1, 1, gap));
  const std::string yaml =
      "faces:\n"
      "  - select: all\n"
      "    layers: {first: 0.002, count: 8, total: 0.08}\n";
  const driver::PipelineResult r = meshAndCheck(m, yaml, 0.05);
  const layers::LayerReport& report = *r.layerReport;
  EXPECT_EQ(report.faces.size(), 6u);
  for (const double z : {0.0, gap}) {
    const layers::FaceLayerReport* plate = faceReport(report, faceNear(m, Vec3(0.5, 0.5, z)));
    ASSERT_NE(plate, nullptr);
    const layers::FaceLayerReport& f = *plate;
    EXPECT_LE(f.total.max, 0.45 * gap * (1 + 1e-9)) << f.name << ": the tops never meet";
    EXPECT_GE(f.total.median, 0.4 * gap) << f.name << ": they meet halfway";
    EXPECT_NEAR(f.first.median, 0.002, 0.002 * 0.01) << f.name << ": first height kept";
    EXPECT_EQ(f.count.median, 8) << f.name << ": count kept";
    EXPECT_GT(f.thinnedShare, 0.5) << f.name;
  }
  EXPECT_GE(report.firstHeightShare, 0.95);
  EXPECT_GT(report.counts.thinnedCurves, 0);
}

// A cube of half-width 0.5 in a box of half-width 1, with a recess `width` wide, `length`
// long and `depth` deep cut into its top (model::makeRecessedCubeInBox), `count` layers of
// `total` (first 0.002) on every face and the recess meshed at size 0.04 or finer: the
// recess's face nearest `probe` keeps its first height and is mostly thinned. Returns that
// face's report.
layers::FaceLayerReport recessCase(double width, double length, double depth, int count,
                                   double total, const Vec3& probe,
                                   const std::vector<Vec3>& otherProbes = {},
                                   std::vector<layers::FaceLayerReport>* others = nullptr) {
  const model::Model m = model::makeRecessedCubeInBox(0.5, width, length, depth, 1.0);
  const double w = width / 2 + 0.01, l = std::min(length / 2, 0.5) + 0.1;
  char yaml[512];
  std::snprintf(yaml, sizeof yaml,
                "faces:\n"
                "  - select: all\n"
                "    layers: {first: 0.002, count: %d, total: %g}\n"
                "  - select: {inside: [%g, %g, %g, %g, %g, 0.51]}\n"
                "    size: %g\n",
                count, total, -w, -l, 0.49 - depth, w, l, std::min(0.04, 0.4 * width));
  const driver::PipelineResult r = meshAndCheck(m, yaml, 0.12);
  const layers::LayerReport& report = *r.layerReport;
  EXPECT_GE(report.firstHeightShare, 0.9);
  const layers::FaceLayerReport* face = faceReport(report, faceNear(m, probe));
  EXPECT_NE(face, nullptr);
  if (!face) return {};
  EXPECT_NEAR(face->first.median, 0.002, 0.002 * 0.01) << face->name;
  EXPECT_GT(face->thinnedShare, 0.5) << face->name;
  for (const Vec3& at : otherProbes) {
    const layers::FaceLayerReport* other = faceReport(report, faceNear(m, at));
    EXPECT_NE(other, nullptr) << at.transpose();
    if (other && others) others->push_back(*other);
  }
  return *face;
}

// A slot 0.08 wide and 0.4 deep through a cube, layers of 0.06 on every face: the slot's
// walls face each other closer than twice the thickness.
TEST(LayerCollisionCases, ThinSlot) {
  const layers::FaceLayerReport wall = recessCase(0.08, 10, 0.4, 6, 0.06, Vec3(0.04, 0, 0.3));
  // Across the slot (the rims' curves lean out of it and may be thicker).
  EXPECT_LE(wall.total.median, 0.45 * 0.08 * (1 + 1e-9)) << "the slot wall's layers fit";
}

// A sphere of radius 0.4 at 0.08 from the bottom wall, layers of 0.1 on the sphere and on
// that wall: thinned where they face each other, as requested elsewhere.
TEST(LayerCollisionCases, SphereNearAWall) {
  const double gap = 0.08;
  const model::Model m = model::makeSphereNearWall(0.4, gap, 0.8);
  const std::string yaml =
      "faces:\n"
      "  - select: {inside: [-0.41, -0.41, -0.73, 0.41, 0.41, 0.09]}\n"
      "    layers: {first: 0.002, count: 8, total: 0.1}\n"
      "  - select: {inside: [-0.81, -0.81, -0.81, 0.81, 0.81, -0.79]}\n"
      "    layers: {first: 0.002, count: 8, total: 0.1}\n"
      "  - select: {inside: [-0.41, -0.41, -0.73, 0.41, 0.41, 0.09]}\n"
      "    size: 0.04\n";
  const driver::PipelineResult r = meshAndCheck(m, yaml, 0.1);
  const layers::LayerReport& report = *r.layerReport;
  ASSERT_EQ(report.faces.size(), 2u);
  for (const layers::FaceLayerReport& f : report.faces) {
    EXPECT_LE(f.total.min, 0.45 * gap * (1 + 1e-9)) << f.name << ": thinned in the gap";
    EXPECT_NEAR(f.total.max, 0.1, 1e-6) << f.name << ": as requested away from it";
    EXPECT_NEAR(f.first.median, 0.002, 0.002 * 0.01) << f.name;
    EXPECT_GT(f.thinnedShare, 0.0) << f.name;
    EXPECT_LT(f.thinnedShare, 0.5) << f.name;
  }
  EXPECT_GE(report.firstHeightShare, 0.9);
  // The thinnest places are in the gap, under the sphere.
  ASSERT_FALSE(report.worst.empty());
  for (const layers::ThinnedPlace& p : report.worst)
    EXPECT_LT(std::hypot(p.point.x(), p.point.y()), 0.3) << p.point.transpose();
}

// A pocket 0.2 wide and 0.2 deep in a cube's top face, layers of 0.15 on every face: its
// four walls and its bottom all run into each other. The walls face each other across 0.2,
// so their layers keep to the proximity rule's share of it (the median: the rims' curves
// lean out of the pocket). The bottom is 0.7 under the box's top, which the rule would let
// it fill to 0.315: it is lowered only where its top runs into the walls' layers, which in
// a pocket 0.2 wide is nearly everywhere, by as much as the walls take (which side of a
// crossing gives way is the collision repair's choice, 8.3: both are lowered in turn).
TEST(LayerCollisionCases, ConcavePocket) {
  std::vector<layers::FaceLayerReport> walls;
  const layers::FaceLayerReport bottom =
      recessCase(0.2, 0.2, 0.2, 6, 0.15, Vec3(0, 0, 0.3),
                 {Vec3(-0.1, 0, 0.4), Vec3(0.1, 0, 0.4), Vec3(0, -0.1, 0.4), Vec3(0, 0.1, 0.4)}, &walls);
  ASSERT_EQ(walls.size(), 4u);
  for (const layers::FaceLayerReport& w : walls)
    EXPECT_LE(w.total.median, 0.45 * 0.2 * (1 + 1e-9)) << w.name << ": the pocket's walls fit";
  EXPECT_LT(bottom.total.max, 0.15 * (1 - 1e-9)) << "the pocket's bottom is lowered everywhere";
  EXPECT_GT(bottom.thinnedShare, 0.9);
}

// Two boxes 0.1 apart in a larger box (the model; LayerGapTest checks the heights),
// here with the gap fraction of the proximity rule set to 0.3 through the pipeline.
TEST(LayerCollisionCases, TwoBoxesCavityDoesNotCross) {
  const model::Model m = model::makeTwoBoxesInBox(0.1, 2.0);
  const std::string yaml =
      "faces:\n"
      "  - select: {inside: [-1.06, -0.51, -0.51, 1.06, 0.51, 0.51]}\n"
      "    layers: {first: 0.002, count: 10, total: 0.12}\n";
  layers::LayerOptions options;
  options.proximity.gapFraction = 0.3;
  const driver::PipelineResult r = meshAndCheck(m, yaml, 0.1, options);
  EXPECT_GE(r.layerReport->firstHeightShare, 0.95);
  for (const double x : {-0.05, 0.05}) {
    const layers::FaceLayerReport* f = faceReport(*r.layerReport, faceNear(m, Vec3(x, 0, 0)));
    ASSERT_NE(f, nullptr);
    EXPECT_LE(f->total.median, 0.3 * 0.1 * (1 + 1e-9)) << f->name;
    EXPECT_EQ(f->count.median, 10) << f->name;
  }
}
