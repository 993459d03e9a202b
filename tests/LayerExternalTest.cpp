// Boundary layers on real CAD (label external): the runs the issue names. Each must give a
// valid conforming mesh (runPipeline checks it against the model), no inverted tet, no
// dihedral angle of 175 degrees or more (layers and fill), and at least 95% of the layered
// wall nodes with their first layer height within 20% of the request.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <memory>
#include <string>

#include "attrib/AttributeSet.h"
#include "common/Predicates.h"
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
  double maxDihedralDeg = 175.0;
};

const Case kCases[] = {
    {"cylinder_head.stp", "faces:\n  - select: all\n    layers: {first: 0.01, count: 5, total: 0.15}\n",
     175.0},
    {"engine_block.stp", "faces:\n  - select: all\n    layers: {first: 0.01, count: 5, total: 0.2}\n",
     175.0},
    // The aircraft: every face inside the box (the symmetry plane y = 0 spans it, so it is
    // not selected and the layers end there).
    {"dlr_f6_box_domain.brep",
     "faces:\n  - select: {inside: [-499, -699, -299, 999, 0.01, 299]}\n"
     "    layers: {first: 0.05, count: 10, total: 5}\n",
     175.0},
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
    flat += w >= 175.0;
    if (t.index < int(r.layerOfTet.size()) && r.layerOfTet[t.index] >= 0)
      worstLayer = std::max(worstLayer, w);
  }
  EXPECT_EQ(inverted, 0) << c.file;
  EXPECT_LT(worstLayer, 175.0) << c.file;
  EXPECT_LT(worst, c.maxDihedralDeg) << c.file;
  std::printf("%s: %d tets, %d layer tets, first height within 20%%: %.1f%% of %d wall nodes, "
              "coverage %.1f%%, largest dihedral %.1f deg in the layers, %.1f deg overall, %d "
              "tets at 175 deg or more; %d blends, %d transitions, %d shrunk, %d pruned, %d "
              "collision curves; layers %.1f s\n",
              c.file, r.mesh.count(mesh::Topo::Tet), report.layerTets,
              100 * report.firstHeightShare, report.wallNodes, 100 * report.coverage, worstLayer,
              worst, flat, report.counts.edgeBlends, report.counts.transitionCells,
              report.counts.shrunkCurves, report.counts.prunedCurves,
              report.counts.collisionCurves, r.times.layers);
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
  EXPECT_LT(worst, 175.0);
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
  std::printf("engine_block (total 1.0): %d tets, first height within 20%%: %.1f%% of %d wall "
              "nodes, thinned %.1f%% of the area, coverage %.1f%%, largest dihedral %.1f deg; "
              "%d proximity, %d convergence, %d collision curves, %d first pairs in %d rounds; "
              "layers %.1f s\n",
              r.mesh.count(mesh::Topo::Tet), 100 * report.firstHeightShare, report.wallNodes,
              100 * report.thinnedShare, 100 * report.coverage, worst,
              report.counts.thinnedCurves, report.counts.convergedCurves,
              report.counts.collisionCurves, report.collisions.firstPairs,
              report.collisions.rounds, r.times.layers);
}
