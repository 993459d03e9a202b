// Layers that would run into each other (thesis ch. 8, issue 5), on a model built in code:
// two boxes 0.1 apart in a larger box with layers on both (first 0.002, 10 layers, total
// 0.12, more than the gap). The layers in the gap are thinned to fit, keeping their first
// height and count; the mesh is valid (runPipeline checks it against the model).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <memory>

#include "attrib/AttributeSet.h"
#include "driver/Pipeline.h"
#include "layers/LayerGrowth.h"
#include "layers/LayerReport.h"
#include "model/Construct.h"
#include "surface/SurfaceMesher.h"

using namespace galm;

namespace {

const char* kBoxLayers = R"(
faces:
  - select: {inside: [-1.06, -0.51, -0.51, 1.06, 0.51, 0.51]}
    layers: {first: 0.002, count: 10, total: 0.12}
)";

}  // namespace

TEST(LayerGap, TwoBoxesLayersThinnedToFitTheGap) {
  const double gap = 0.1;
  const model::Model m = model::makeTwoBoxesInBox(gap, 2.0);
  const attrib::AttributeSet set = attrib::parseAttributes(kBoxLayers, "gap.yaml", m);
  surface::SurfaceOptions so;
  so.size = 0.1;
  mesh::Mesh mesh = surface::meshSurface(m, so);
  const layers::LayerResult r = layers::growLayers(mesh, m, layers::layerSpecsOf(set));
  EXPECT_GT(r.counts.thinnedCurves, 0);
  int inGap = 0, outside = 0;
  for (size_t c = 0; c < r.curves.size(); ++c) {
    const layers::GrowthCurve& curve = r.curves[c];
    if (r.isBlendCurve[c] || curve.layerCount() == 0) continue;
    const Vec3& base = curve.nodes.front();
    const double height = (curve.nodes.back() - base).norm();
    // The first height is kept everywhere (nothing else here would change it).
    EXPECT_NEAR((curve.nodes[1] - base).norm(), 0.002, 0.002 * 0.01) << base.transpose();
    const Vec3 d = (curve.nodes.back() - base) / height;
    if (std::abs(std::abs(base.x()) - gap / 2) < 1e-9 && std::abs(base.y()) < 0.45 &&
        std::abs(base.z()) < 0.45 && std::abs(d.x()) > 0.99) {
      // Straight across the gap: each side at most 0.45 of it, so the tops do not meet.
      ++inGap;
      EXPECT_LE(height, 0.45 * gap * (1 + 1e-9)) << base.transpose();
      EXPECT_EQ(curve.layerCount(), 10) << "the count fits at the first height: kept";
    } else if (std::abs(std::abs(base.x()) - (1 + gap / 2)) < 1e-9 && std::abs(d.x()) > 0.99) {
      ++outside;  // the outer end faces look at the far wall: their layers are as asked
      EXPECT_NEAR(height, 0.12, 1e-9) << base.transpose();
    }
  }
  EXPECT_GT(inGap, 20);
  EXPECT_GT(outside, 20);
}

TEST(LayerGap, TwoBoxesMeshIsValidWithTheFirstLayerKept) {
  const model::Model m = model::makeTwoBoxesInBox(0.1, 2.0);
  driver::PipelineOptions opt;
  opt.strictLayers = true;
  opt.surface.size = 0.1;
  opt.attributes = std::make_shared<const attrib::AttributeSet>(
      attrib::parseAttributes(kBoxLayers, "gap.yaml", m));
  const driver::PipelineResult r = driver::runPipeline(m, opt);  // throws if invalid
  ASSERT_TRUE(r.layerReport.has_value());
  EXPECT_GT(r.layerReport->layerTets, 0);
  EXPECT_GE(r.layerReport->firstHeightShare, 0.95);
  EXPECT_GT(r.layerReport->counts.thinnedCurves, 0);
  // The report says where: the two faces across the gap are the ones mostly thinned, and
  // the thinnest places are in the gap.
  const layers::LayerReport& report = *r.layerReport;
  int mostlyThinned = 0;
  for (const layers::FaceLayerReport& f : report.faces) mostlyThinned += f.thinnedShare > 0.5;
  EXPECT_EQ(mostlyThinned, 2);
  EXPECT_GT(report.thinnedShare, 0.0);
  EXPECT_LT(report.thinnedShare, 0.5);
  ASSERT_FALSE(report.worst.empty());
  EXPECT_LE(int(report.worst.size()), layers::kWorstPlaces);
  for (const layers::ThinnedPlace& p : report.worst) {
    EXPECT_LT(std::abs(p.point.x()), 0.06) << p.point.transpose();
    EXPECT_LT(p.total, p.targetTotal);
  }
  for (size_t k = 1; k < report.worst.size(); ++k)
    EXPECT_LE(report.worst[k - 1].total / report.worst[k - 1].targetTotal,
              report.worst[k].total / report.worst[k].targetTotal)
        << "worst first";
}
