// Boundary layers on real CAD (label external): the runs the issue names. Each must give a
// valid conforming mesh (runPipeline checks it against the model), no inverted tet, no
// dihedral angle of 175 degrees or more (layers and fill), none of 174 or more in the layers,
// at least 95% of the layered wall nodes with their first layer height within 20% of the
// request, and at least 95% of the layered area with the full layer count.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <memory>
#include <string>

#include "attrib/AttributeSet.h"
#include "common/Predicates.h"
#include "common/Thresholds.h"
#include "driver/Pipeline.h"
#include "layers/LayerReport.h"
#include "mesh/Quality.h"
#include "model/Model.h"

using namespace galm;

namespace {

struct Case {
  const char* file;
  const char* attributes;
  /// Largest dihedral angle allowed anywhere, the fill included (the bound).
  double maxDihedralDeg = kFlatDihedralDeg;
};

// Every face of these cases has layers (the aircraft's symmetry plane aside, where they
// end), so the full layer count may be missing only where pruning (6.5) or the collision
// repair (8.3) took layers off; the share of the layered area with the full count must stay
// at the 95% the suite asks of the first heights.
constexpr double kMinCoverage = 0.95;

const Case kCases[] = {
    {"cylinder_head.stp", "faces:\n  - select: all\n    layers: {first: 0.01, count: 5, total: 0.15}\n",
     kFlatDihedralDeg},
    {"engine_block.stp", "faces:\n  - select: all\n    layers: {first: 0.01, count: 5, total: 0.2}\n",
     kFlatDihedralDeg},
    // The aircraft: every face inside the box (the symmetry plane y = 0 spans it, so it is
    // not selected and the layers end there).
    {"dlr_f6_box_domain.brep",
     "faces:\n  - select: {inside: [-499, -699, -299, 999, 0.01, 299]}\n"
     "    layers: {first: 0.05, count: 10, total: 5}\n",
     kFlatDihedralDeg},
};

class LayerExternal : public ::testing::TestWithParam<Case> {};

}  // namespace

TEST_P(LayerExternal, ValidLayersWithTheRequestedFirstHeight) {
  const Case& c = GetParam();
  const model::Model model = model::Model::load(std::string(GALM_EXTERNAL_DIR) + "/" + c.file);
  driver::PipelineOptions opt;
  opt.strictLayers = true;
  opt.attributes = std::make_shared<const attrib::AttributeSet>(
      attrib::parseAttributes(c.attributes, std::string(c.file) + ".yaml", model));
  const driver::PipelineResult r = driver::runPipeline(model, opt);
  ASSERT_TRUE(r.layerReport.has_value());
  const layers::LayerReport& report = *r.layerReport;
  EXPECT_GT(report.layerTets, 0);
  EXPECT_GE(report.firstHeightShare, 0.95) << c.file;
  int inverted = 0, flat = 0;
  double worstLayer = 0, worst = 0;
  for (mesh::Entity t : r.mesh.entities(3)) {
    const auto v = r.mesh.vertices(t);
    const Vec3 &a = r.mesh.point(v[0]), &b = r.mesh.point(v[1]), &p = r.mesh.point(v[2]),
               &d = r.mesh.point(v[3]);
    if (orient3d(a, b, p, d) <= 0) ++inverted;
    double angles[6];
    mesh::tetDihedralAngles(a, b, p, d, angles);
    const double w = *std::max_element(angles, angles + 6);
    worst = std::max(worst, w);
    flat += w >= kFlatDihedralDeg;
    if (t.index < int(r.layerOfTet.size()) && r.layerOfTet[t.index] >= 0)
      worstLayer = std::max(worstLayer, w);
  }
  EXPECT_EQ(inverted, 0) << c.file;
  EXPECT_LT(worstLayer, kLayerMaxDihedralDeg) << c.file;  // the prism validity bound (6.2.3)
  EXPECT_LT(worst, c.maxDihedralDeg) << c.file;
  EXPECT_EQ(flat, 0) << c.file;
  EXPECT_GE(report.coverage, kMinCoverage) << c.file;
}

INSTANTIATE_TEST_SUITE_P(Cases, LayerExternal, ::testing::ValuesIn(kCases),
                         [](const ::testing::TestParamInfo<Case>& info) {
                           std::string n = info.param.file;
                           for (char& ch : n)
                             if (!isalnum(static_cast<unsigned char>(ch))) ch = '_';
                           return n;
                         });

// Issue 5: layers far thicker than half the engine block's walls (total 1.0 on every face)
// are thinned to fit, with the first height kept at 90% of the wall nodes or more, and the
// report says where and by how much.
TEST(LayerExternalThick, EngineBlockLayersThinnedToFitTheWalls) {
  const model::Model model =
      model::Model::load(std::string(GALM_EXTERNAL_DIR) + "/engine_block.stp");
  driver::PipelineOptions opt;
  opt.strictLayers = true;
  opt.attributes = std::make_shared<const attrib::AttributeSet>(attrib::parseAttributes(
      "faces:\n  - select: all\n    layers: {first: 0.01, count: 5, total: 1.0}\n",
      "engine_block_thick.yaml", model));
  const driver::PipelineResult r = driver::runPipeline(model, opt);  // throws if invalid
  ASSERT_TRUE(r.layerReport.has_value());
  const layers::LayerReport& report = *r.layerReport;
  EXPECT_GE(report.firstHeightShare, 0.9);
  int inverted = 0;
  double worst = 0;
  for (mesh::Entity t : r.mesh.entities(3)) {
    const auto v = r.mesh.vertices(t);
    const Vec3 &a = r.mesh.point(v[0]), &b = r.mesh.point(v[1]), &p = r.mesh.point(v[2]),
               &d = r.mesh.point(v[3]);
    if (orient3d(a, b, p, d) <= 0) ++inverted;
    worst = std::max(worst, mesh::tetMaxDihedralAngle(a, b, p, d));
  }
  EXPECT_EQ(inverted, 0);
  EXPECT_LT(worst, kFlatDihedralDeg);
  // Where and how much: most of the area is thinned (the walls are thinner than 2.0), the
  // faces say how far, and the worst places are listed with their totals.
  EXPECT_GT(report.thinnedShare, 0.5);
  int thinnedFaces = 0;
  for (const layers::FaceLayerReport& f : report.faces) {
    thinnedFaces += f.thinnedShare > 0;
    // NaN where a face kept no layers at all (its totals are an empty set).
    EXPECT_FALSE(f.total.max > 1.0 * (1 + 1e-9)) << f.name;
  }
  EXPECT_GT(thinnedFaces, 100);
  ASSERT_EQ(int(report.worst.size()), layers::kWorstPlaces);
  for (const layers::ThinnedPlace& p : report.worst) EXPECT_LT(p.total, p.targetTotal);
  EXPECT_GT(report.collisions.firstPairs, 0) << "the collision repair had work to do";
}
