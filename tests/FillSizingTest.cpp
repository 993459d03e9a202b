// The fill's refinement beside the layers (FillSizing.h): the graded size field itself, the
// sizes a thin slab with layers asks for (against the formula, vertex by vertex), none for
// a thick box, and the whole pipeline on the thin slab: meshed again finer, said so in the
// report, with no flat tet.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <set>

#include "attrib/AttributeSet.h"
#include "driver/Pipeline.h"
#include "layers/FillSizing.h"
#include "layers/LayerGrowth.h"
#include "mesh/Quality.h"
#include "model/Construct.h"
#include "surface/SurfaceMesher.h"

using namespace galm;

namespace {

// Layers on the bottom face (z = 0) of a box: 5 of first height 0.01, ratio 1.2.
constexpr double kFirst = 0.01;
const double kTotal = kFirst * (std::pow(1.2, 5) - 1) / 0.2;

int bottomOf(const model::Model& m) {
  for (int f = 0; f < m.count(2); ++f)
    if (std::abs(m.centroid(EntityId{2, f}).z()) < 1e-9) return f;
  return -1;
}

layers::LayerTotalAt bottomLayers(int bottom) {
  return [bottom](FaceUse use, const Vec3&) -> std::optional<double> {
    if (use.face == bottom) return kTotal;  // a one-region box: only its inner use has a region
    return std::nullopt;
  };
}

double meanEdgeAt(const mesh::Mesh& m, mesh::Entity v) {
  double sum = 0;
  int n = 0;
  for (mesh::Entity e : m.up(v))
    if (m.classification(e).dim < 3) sum += (m.point(m.down(e, 0)) - m.point(m.down(e, 1))).norm(), ++n;
  return sum / n;
}

}  // namespace

// min_i (s_i + grading |x - p_i|), by hand on two points; +infinity with none.
TEST(FillSizing, TheFieldIsTheSmallestGradedSizeOfItsPoints) {
  const layers::FillSizes field({Vec3(0, 0, 0), Vec3(10, 0, 0)}, {1.0, 0.1}, 0.5);
  EXPECT_EQ(field.count(), 2);
  EXPECT_DOUBLE_EQ(field.smallest(), 0.1);
  EXPECT_DOUBLE_EQ(field.at(Vec3(0, 0, 0)), 1.0);
  EXPECT_DOUBLE_EQ(field.at(Vec3(9, 0, 0)), 0.6);        // 0.1 + 0.5, not 1 + 4.5
  EXPECT_DOUBLE_EQ(field.at(Vec3(1, 0, 0)), 1.5);        // 1 + 0.5, not 0.1 + 4.5
  EXPECT_DOUBLE_EQ(field.at(Vec3(10, 3, 4)), 0.1 + 2.5);  // the far one, 5 away
  const layers::FillSizes none({}, {}, 0.5);
  EXPECT_TRUE(std::isinf(none.at(Vec3(0, 0, 0))));
}

// A slab 0.02 thick meshed at 0.25 with 0.0744 of layers asked on its bottom: the
// proximity rule keeps a third of the gap for the fill, so the slab left is 2/3 of it and
// every bottom vertex asks for 8 times that (or 1/8 of its mesh size, if larger). The same
// layers in a unit cube leave a fill far thicker than the triangles: nothing is asked.
TEST(FillSizing, AThinSlabWithLayersAsksForTheSizeItsFillNeeds) {
  const double gap = 0.02, size = 0.25;
  const model::Model slab = model::makeBox(Vec3(0, 0, 0), Vec3(1, 1, gap));
  surface::SurfaceOptions so;
  so.size = size;
  const mesh::Mesh m = surface::meshSurface(slab, so);
  const int bottom = bottomOf(slab);
  ASSERT_GE(bottom, 0);
  const layers::ProximityOptions proximity;
  const layers::FillSizingOptions options;
  const layers::FillSizes sizes = layers::fillSizes(m, slab, bottomLayers(bottom), proximity, options);
  int expected = 0;
  double smallest = INFINITY;
  for (mesh::Entity v : m.entities(0)) {
    const EntityId on = m.classification(v);
    const bool onBottom = std::abs(m.point(v).z()) < 1e-12;
    if (!onBottom) continue;
    const double h = meanEdgeAt(m, v);
    const double layers = std::min(kTotal, layers::proximityLimit(gap, h, proximity));
    const double want = std::max(options.maxSlabAspect * (gap - layers), h / options.maxRefinement);
    if (want * options.minGain < h) {
      ++expected;
      smallest = std::min(smallest, want);
      // The field at the vertex is at most its own size (another may be smaller nearby).
      EXPECT_LE(sizes.at(m.point(v)), want * (1 + 1e-12)) << "at " << m.point(v).transpose() << " on " << on.dim;
    }
  }
  ASSERT_GT(expected, 0);
  EXPECT_EQ(sizes.count(), expected);
  EXPECT_NEAR(sizes.smallest(), smallest, 1e-12 * smallest);
  // 2/3 of the gap, 8 times: about 0.107, well under the mesh size.
  EXPECT_NEAR(smallest, 8 * gap * 2 / 3, 0.01);

  const model::Model cube = model::makeBox(Vec3(0, 0, 0), Vec3(1, 1, 1));
  const mesh::Mesh c = surface::meshSurface(cube, so);
  EXPECT_EQ(layers::fillSizes(c, cube, bottomLayers(bottomOf(cube)), proximity, options).count(), 0);
  // Off: nothing asked even in the slab.
  layers::FillSizingOptions off;
  off.maxSlabAspect = 0;
  EXPECT_EQ(layers::fillSizes(m, slab, bottomLayers(bottom), proximity, off).count(), 0);
}

// The pipeline on that slab: the surface is meshed again with the bottom's triangles no
// longer than the size asked (within the grading over a triangle), the report says so,
// the mesh is valid (runPipeline throws otherwise) and has no tet of 175 degrees or more.
// A thin wall's stacks fill their share of the gap: one of two walls' (under half) leaves
// the fill 1 - 2 share of it, a wall's alone (over half) 1 - share. A slab 0.05 thick at
// size 0.25: share 2/5 leaves 0.01, share 3/4 leaves 0.0125; each asks 8 times that
// (under the mesh size: the slab aspect rule).
TEST(FillSizing, AThinWallsStackLeavesTheFillItsShareOfTheGap) {
  const double gap = 0.05, size = 0.25;
  const model::Model slab = model::makeBox(Vec3(0, 0, 0), Vec3(1, 1, gap));
  surface::SurfaceOptions so;
  so.size = size;
  const mesh::Mesh m = surface::meshSurface(slab, so);
  const int bottom = bottomOf(slab);
  ASSERT_GE(bottom, 0);
  auto stacks = [bottom](double share) -> layers::LayerTotalAt {
    return [bottom, share](FaceUse use, const Vec3&) -> std::optional<layers::LayerHeight> {
      if (use.face == bottom) return layers::LayerHeight(1.0, share);  // the share, not the total, binds
      return std::nullopt;
    };
  };
  const layers::FillSizingOptions options;
  for (const auto& [share, left] : {std::pair{0.4, 1 - 2 * 0.4}, std::pair{0.75, 1 - 0.75}}) {
    const layers::FillSizes sizes = layers::fillSizes(m, slab, stacks(share), {}, options);
    ASSERT_GT(sizes.count(), 0) << share;
    EXPECT_NEAR(sizes.smallest(), options.maxSlabAspect * left * gap, 1e-9) << share;
  }
}

TEST(FillSizing, ThePipelineMeshesAThinSlabAgainFinerAndSaysSo) {
  const double gap = 0.02, size = 0.25;
  const model::Model slab = model::makeBox(Vec3(0, 0, 0), Vec3(1, 1, gap));
  const int bottom = bottomOf(slab);
  driver::PipelineOptions opt;
  opt.surface.size = size;
  opt.attributes = std::make_shared<const attrib::AttributeSet>(attrib::parseAttributes(
      "faces:\n  - select: " + std::to_string(bottom) + "\n    layers: {first: 0.01, ratio: 1.2, count: 5}\n",
      "slab.yaml", slab));
  const driver::PipelineResult r = driver::runPipeline(slab, opt);
  ASSERT_TRUE(r.layerReport.has_value());
  EXPECT_GT(r.layerReport->fillRefinedVertices, 0);
  EXPECT_EQ(r.layerReport->fillRefinedVertices, r.fillRefinedVertices);
  EXPECT_NEAR(r.fillRefinedSize, 8 * gap * 2 / 3, 0.01);
  double longest = 0;
  for (mesh::Entity e : r.mesh.entities(1)) {
    const EntityId on = r.mesh.classification(e);
    if (!(on == EntityId{2, bottom})) continue;
    longest = std::max(longest, (r.mesh.point(r.mesh.down(e, 0)) - r.mesh.point(r.mesh.down(e, 1))).norm());
  }
  EXPECT_GT(longest, 0);
  EXPECT_LT(longest, 1.5 * r.fillRefinedSize);  // Gmsh's edges run up to ~1.4 of the size
  double worst = 0;
  for (mesh::Entity t : r.mesh.entities(3)) {
    const auto v = r.mesh.vertices(t);
    double angles[6];
    mesh::tetDihedralAngles(r.mesh.point(v[0]), r.mesh.point(v[1]), r.mesh.point(v[2]),
                            r.mesh.point(v[3]), angles);
    worst = std::max(worst, *std::max_element(angles, angles + 6));
  }
  EXPECT_LT(worst, 175.0);
}

// The ceiling: past it the field asks nothing (and a query looks at few points).
TEST(FillSizing, TheFieldAsksNothingOverItsCeiling) {
  const layers::FillSizes field({Vec3(0, 0, 0)}, {0.1}, 0.5, 1.0);
  EXPECT_DOUBLE_EQ(field.at(Vec3(1, 0, 0)), 0.6);
  EXPECT_DOUBLE_EQ(field.at(Vec3(1.8, 0, 0)), 1.0);
  EXPECT_TRUE(std::isinf(field.at(Vec3(2, 0, 0))));
}
