// Layers that meet faces without layers on real CAD (issue 17, label external): the wing of
// the ONERA M6 and the DLR-F6 airliner on their symmetry planes, the U-bend pipe at its
// inlet and outlet, the block-decomposed aircraft across its block interfaces. Each run
// must give a valid conforming mesh (runPipeline checks it against the model) with no
// dihedral angle of 175 degrees or more; the first layer height is measured from the mesh
// alone (FirstHeights.h), at the wall vertices on the junction edges and over all of them.
#include <gtest/gtest.h>

#include "common/Thresholds.h"

#include <algorithm>
#include <cstdio>
#include <memory>
#include <set>
#include <string>

#include "FirstHeights.h"
#include "attrib/AttributeSet.h"
#include "driver/Pipeline.h"
#include "layers/LayerReport.h"
#include "mesh/Quality.h"
#include "model/Model.h"

using namespace galm;

namespace {

struct Case {
  const char* file;
  const char* attributes;
  double first;           // the attribute file's first height
  int elementsPerCircle;  // curvature sizing (coarser on the long pipe, to keep it small)
  double junctionShare;   // required share of junction wall vertices within 20%
  double wallShare;       // required share of all wall vertices within 20%
  double coverage;        // required coverage (the issue's: 98% on wings and pipes, 95% on
                          // the airliner)
};

const Case kCases[] = {
    // The wing inside the half-sphere far field (chord 1, R = 100): its faces are the ones
    // inside a box around it; the symmetry plane is not.
    {"onera_m6_halfsphere_domain.igs",
     "faces:\n  - select: {inside: [-5, -5, -5, 5, 5, 5]}\n    size: 0.04\n"
     "    layers: {first: 0.0005, ratio: 1.2, count: 10}\n",
     0.0005, 32, 0.95, 0.98, 0.98},
    // The aircraft: every face inside the box but the symmetry plane y = 0 (issue 4's spec).
    {"dlr_f6_box_domain.brep",
     "faces:\n  - select: {inside: [-499, -699, -299, 999, 0.01, 299]}\n"
     "    layers: {first: 0.05, count: 10, total: 5}\n",
     0.05, 32, 0.95, 0.98, 0.95},
    // The pipe's wall (faces 0, 2, 4); the inlet and outlet disks at x = -3.5 have none.
    {"u_bend_pipe.step",
     "size: 0.03\nfaces:\n  - select: [0, 2, 4]\n    layers: {first: 0.0005, ratio: 1.2, count: 8}\n",
     0.0005, 16, 0.95, 0.98, 0.98},
};

class LayerJunctionExternal : public ::testing::TestWithParam<Case> {};

}  // namespace

TEST_P(LayerJunctionExternal, LayersRunOntoTheFacesWithoutLayers) {
  const Case& c = GetParam();
  const model::Model model = model::Model::load(std::string(GALM_EXTERNAL_DIR) + "/" + c.file);
  driver::PipelineOptions opt;  // strict layers: any failure of the layer stage throws
  opt.surface.elementsPerCircle = c.elementsPerCircle;
  opt.volumeTolerance = 0;  // one pass: the layers, not the chord volume, are under test
  opt.attributes = std::make_shared<const attrib::AttributeSet>(
      attrib::parseAttributes(c.attributes, std::string(c.file) + ".yaml", model));
  const driver::PipelineResult r = driver::runPipeline(model, opt);  // throws if invalid
  ASSERT_TRUE(r.layerReport.has_value());
  const layers::LayerReport& report = *r.layerReport;
  std::set<int> layered;
  for (const layers::FaceLayerReport& f : report.faces) layered.insert(f.use.face);
  const firstheights::FirstHeights h = firstheights::measure(r.mesh, model, layered, c.first);
  ASSERT_GT(h.junctionVertices, 0) << c.file;
  EXPECT_GE(h.junctionWithin, c.junctionShare * h.junctionVertices) << c.file;
  EXPECT_GE(h.wallWithin, c.wallShare * h.wallVertices) << c.file;
  EXPECT_GE(report.coverage, c.coverage) << c.file;
  double worst = 0;
  for (mesh::Entity t : r.mesh.entities(3)) {
    const auto v = r.mesh.vertices(t);
    worst = std::max(worst, mesh::tetMaxDihedralAngle(r.mesh.point(v[0]), r.mesh.point(v[1]),
                                                     r.mesh.point(v[2]), r.mesh.point(v[3])));
  }
  EXPECT_LT(worst, kFlatDihedralDeg) << c.file;  // no flat tet (Thresholds.h)
}

INSTANTIATE_TEST_SUITE_P(Cases, LayerJunctionExternal, ::testing::ValuesIn(kCases),
                         [](const ::testing::TestParamInfo<Case>& info) {
                           std::string n = info.param.file;
                           for (char& ch : n)
                             if (!isalnum(static_cast<unsigned char>(ch))) ch = '_';
                           return n;
                         });

// The block-decomposed aircraft (27 regions): its walls meet the block interfaces, where
// curves of the regions on either side are shared, and the blocks around the wing are
// thinner than the mesh size (0.0007 to 0.003 against 0.008): the surface is meshed again
// finer there (FillSizing.h), and at the leading and trailing edges, where the interface
// plane z = 0 continues the wing's surfaces at 170-180 degrees, the curves stay interior
// (5.6 (e), JunctionCheck::WideAngle). The figures: 95% of the junction wall
// vertices and 98% of all with the first height within 20%, coverage 95%, no tet of 175
// degrees; every junction curve accounted for in the report, no face peeled.
TEST(LayerJunctionExternalMultiblock, AircraftAcrossBlockInterfacesKeepsItsLayersWithNoFacePeeled) {
  const model::Model model =
      model::Model::load(std::string(GALM_EXTERNAL_DIR) + "/simple_plane_multiblock.brep");
  driver::PipelineOptions opt;
  opt.volumeTolerance = 0;
  opt.attributes = std::make_shared<const attrib::AttributeSet>(attrib::parseAttributes(
      "faces:\n  - select: [0, 12, 18, 21, 29, 33, 36, 40, 46, 51, 55, 62, 65, 70, 80, 82, 86, "
      "91, 96, 99, 102, 103]\n    size: 0.01\n    layers: {first: 0.00002, ratio: 1.2, count: 8}\n",
      "simple_plane.yaml", model));
  const driver::PipelineResult r = driver::runPipeline(model, opt);  // throws if invalid
  ASSERT_TRUE(r.layerReport.has_value());
  const layers::LayerReport& report = *r.layerReport;
  std::set<int> layered;
  for (const layers::FaceLayerReport& f : report.faces) layered.insert(f.use.face);
  const firstheights::FirstHeights h = firstheights::measure(r.mesh, model, layered, 0.00002);
  ASSERT_GT(h.junctionVertices, 0);
  EXPECT_GE(h.junctionWithin, 0.95 * h.junctionVertices);
  EXPECT_GE(h.wallWithin, 0.98 * h.wallVertices);
  EXPECT_GE(report.coverage, 0.95);
  EXPECT_GT(report.fillRefinedVertices, 0);  // the thin blocks around the wing
  double worst = 0;
  for (mesh::Entity t : r.mesh.entities(3)) {
    const auto v = r.mesh.vertices(t);
    worst = std::max(worst, mesh::tetMaxDihedralAngle(r.mesh.point(v[0]), r.mesh.point(v[1]),
                                                     r.mesh.point(v[2]), r.mesh.point(v[3])));
  }
  EXPECT_LT(worst, kFlatDihedralDeg);
  int junctionCurves = 0, accounted = 0, wide = 0;
  for (const layers::JunctionReport& j : report.junctions) {
    junctionCurves += j.curves;
    for (int n : j.byCheck) accounted += n;
    wide += j.byCheck[size_t(layers::JunctionCheck::WideAngle)];
  }
  EXPECT_GT(junctionCurves, 0);
  EXPECT_EQ(accounted, junctionCurves);
  EXPECT_GT(wide, 0);  // the leading and trailing edges
  for (const auto& [face, why] : report.peeledFaces) EXPECT_FALSE(why.empty()) << face;
  // The interfaces are planes that cut the walls: every face's retriangulation is planned
  // (no face is peeled; curves are, one by one, where a layer cell on them stays invalid).
  EXPECT_TRUE(report.peeledFaces.empty()) << report.peeledFaces.size() << " faces peeled, the first "
                                          << report.peeledFaces.front().first << ": "
                                          << report.peeledFaces.front().second;
}
