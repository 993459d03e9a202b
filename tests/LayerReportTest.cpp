// The boundary layer report (LayerReport.h): exact figures on a layer result built by hand,
// then the invariants of a real run on a sphere in a box (first heights as requested, full
// coverage, every wall node within the 20% first-height tolerance).
#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <nlohmann/json.hpp>
#include <set>
#include <string>
#include <vector>

#include "attrib/AttributeSet.h"
#include "driver/Pipeline.h"
#include "layers/LayerReport.h"
#include "model/Construct.h"
#include "ExpectError.h"

using namespace galm;
using mesh::Entity;
using mesh::Topo;

namespace {

constexpr EntityId kFace0{2, 0}, kFace1{2, 1}, kRegion{3, 0};

// A straight curve up +z from `base` with its nodes at the given heights.
layers::GrowthCurve curveAt(Entity base, const Vec3& p, const std::vector<double>& heights) {
  layers::GrowthCurve c;
  c.base = base;
  c.subset = 0;
  c.nodes.push_back(p);
  c.classification.push_back(kFace0);
  for (double h : heights) {
    c.nodes.push_back(p + Vec3(0, 0, h));
    c.classification.push_back(kRegion);
  }
  return c;
}

attrib::LayerStack stack(double first, double total, int count) {
  attrib::LayerStack s;
  s.first = first;
  s.total = total;
  s.count = count;
  return s;
}

// Face 0 (use +1): the unit square as two triangles T0 = (v0, v1, v2), T1 = (v0, v2, v3),
// curves c0..c3 at v0..v3 asked for 3 layers from 0.01:
//   c0 first 0.01 (exact), c1 first 0.0125 (+25%: out), c2 first 0.011 (+10%), all 3 layers;
//   c3 first 0.009 (-10%) but only 2 layers (pruned), so T1 is not covered.
// Face 1 (use -1): one triangle (v4, v5, v6) at z = 1 of area 0.5, curves c4, c5 asked for
// 2 layers from 0.02 and got them, and c6, an extra blend curve whose odd first height
// must not count.
struct HandMade {
  model::Model model = model::makeBox(Vec3(0, 0, 0), Vec3(1, 1, 1));
  mesh::Mesh mesh;
  layers::LayerResult result;

  HandMade() {
    model.setName(kFace0, "wall");
    const std::vector<Vec3> p = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0},
                                 {0, 0, 1}, {1, 0, 1}, {0, 1, 1}};
    std::vector<Entity> v;
    for (int i = 0; i < 7; ++i) v.push_back(mesh.createVertex(p[i], i < 4 ? kFace0 : kFace1));
    auto tri = [&](int a, int b, int c, EntityId on) {
      Entity vs[3] = {v[a], v[b], v[c]};
      return mesh.buildEntity(Topo::Triangle, on, vs);
    };
    const Entity t0 = tri(0, 1, 2, kFace0), t1 = tri(0, 2, 3, kFace0), t2 = tri(4, 5, 6, kFace1);
    auto& r = result;
    r.curves = {curveAt(v[0], p[0], {0.01, 0.022, 0.0364}),
                curveAt(v[1], p[1], {0.0125, 0.03, 0.04}),
                curveAt(v[2], p[2], {0.011, 0.024, 0.038}),
                curveAt(v[3], p[3], {0.009, 0.02}),
                curveAt(v[4], p[4], {0.02, 0.04}),
                curveAt(v[5], p[5], {0.02, 0.05}),
                curveAt(v[6], p[6], {0.5})};
    const attrib::LayerStack a = stack(0.01, 0.0364, 3), b = stack(0.02, 0.04, 2);
    r.requested = {a, a, a, a, b, b, stack(0.02, 0.02, 1)};
    r.curvesAtBase = {1, 2, 1, 1, 2, 2, 0};
    r.isBlendCurve = {0, 0, 0, 0, 0, 0, 1};
    r.faceUses = {{FaceUse{0, +1}, t0, {0, 1, 2}},
                  {FaceUse{0, +1}, t1, {0, 2, 3}},
                  {FaceUse{1, -1}, t2, {4, 5, 6}}};
    r.layeredTriangles = 3;
    r.prisms = 7;
    r.layerTets = 24;
    r.counts.growthCurves = 7;
    r.counts.blendCurves = 1;
    r.counts.prunedCurves = 1;
  }
};

constexpr double kTight = 1e-12;

}  // namespace

TEST(LayerReport, HandMadeFacesHaveExactFigures) {
  HandMade h;
  const layers::LayerReport rep = layers::makeLayerReport(h.result, h.mesh, h.model);
  ASSERT_EQ(rep.faces.size(), 2u);  // sorted by use: (0, +1) then (1, -1)

  const layers::FaceLayerReport& f = rep.faces[0];
  EXPECT_EQ(f.use, (FaceUse{0, +1}));
  EXPECT_EQ(f.name, "wall");
  EXPECT_EQ(f.triangles, 2);
  EXPECT_EQ(f.curves, 4);
  EXPECT_NEAR(f.area, 1.0, kTight);
  EXPECT_NEAR(f.requestedFirst, 0.01, kTight);
  EXPECT_NEAR(f.requestedTotal, 0.0364, kTight);
  EXPECT_EQ(f.requestedCount, 3);
  EXPECT_NEAR(f.first.min, 0.009, kTight);
  EXPECT_NEAR(f.first.median, 0.0105, kTight);  // mean of the middle two, 0.01 and 0.011
  EXPECT_NEAR(f.first.max, 0.0125, kTight);
  EXPECT_NEAR(f.total.min, 0.02, kTight);
  EXPECT_NEAR(f.total.median, 0.0372, kTight);  // (0.0364 + 0.038) / 2
  EXPECT_NEAR(f.total.max, 0.04, kTight);
  EXPECT_EQ(f.count.min, 2);
  EXPECT_EQ(f.count.median, 3);
  EXPECT_EQ(f.count.max, 3);
  EXPECT_NEAR(f.coverage, 0.5, kTight);  // T1 has the pruned c3
  EXPECT_EQ(f.curvesPerVertex.min, 1);
  EXPECT_NEAR(f.curvesPerVertex.mean, 1.25, kTight);
  EXPECT_EQ(f.curvesPerVertex.max, 2);
  EXPECT_EQ(f.wallNodes, 4);
  EXPECT_EQ(f.wallNodesWithinTolerance, 3);  // v1's 25% is out
  EXPECT_NEAR(f.firstHeightShare, 0.75, kTight);

  const layers::FaceLayerReport& g = rep.faces[1];
  EXPECT_EQ(g.use, (FaceUse{1, -1}));
  EXPECT_EQ(g.name, "face_1");
  EXPECT_EQ(g.curves, 2);  // the blend curve c6 is not one of the face's curves
  EXPECT_NEAR(g.first.max, 0.02, kTight);
  EXPECT_NEAR(g.total.median, 0.045, kTight);
  EXPECT_NEAR(g.coverage, 1.0, kTight);
  EXPECT_EQ(g.wallNodes, 2);
  EXPECT_EQ(g.wallNodesWithinTolerance, 2);
  EXPECT_EQ(g.curvesPerVertex.mean, 2);

  EXPECT_EQ(rep.wallNodes, 6);
  EXPECT_EQ(rep.wallNodesWithinTolerance, 5);
  EXPECT_NEAR(rep.firstHeightShare, 5.0 / 6.0, kTight);
  EXPECT_NEAR(rep.area, 1.5, kTight);
  EXPECT_NEAR(rep.coverage, 1.0 / 1.5, kTight);
  EXPECT_EQ(rep.layeredTriangles, 3);
  EXPECT_EQ(rep.prisms, 7);
  EXPECT_EQ(rep.layerTets, 24);
  EXPECT_EQ(rep.counts.prunedCurves, 1);
  EXPECT_EQ(rep.counts.blendCurves, 1);
}

TEST(LayerReport, ToleranceIsAParameter) {
  HandMade h;
  // At 30% v1's 25% passes too; at 5% only v0 (exact) and the two exact curves of face 1.
  EXPECT_EQ(layers::makeLayerReport(h.result, h.mesh, h.model, 0.3).wallNodesWithinTolerance, 6);
  EXPECT_EQ(layers::makeLayerReport(h.result, h.mesh, h.model, 0.05).wallNodesWithinTolerance, 3);
}

TEST(LayerReport, JsonAndTextCarryTheFigures) {
  HandMade h;
  const layers::LayerReport rep = layers::makeLayerReport(h.result, h.mesh, h.model);
  const auto j = nlohmann::json::parse(layers::toJson(rep));
  ASSERT_EQ(j["faces"].size(), 2u);
  EXPECT_EQ(j["faces"][0]["name"], "wall");
  EXPECT_EQ(j["faces"][0]["side"], 1);
  EXPECT_DOUBLE_EQ(j["faces"][0]["requested"]["first"].get<double>(), 0.01);
  EXPECT_DOUBLE_EQ(j["faces"][0]["achieved"]["first"]["median"].get<double>(), 0.0105);
  EXPECT_DOUBLE_EQ(j["faces"][0]["achieved"]["count"]["min"].get<double>(), 2);
  EXPECT_DOUBLE_EQ(j["faces"][0]["coverage"].get<double>(), 0.5);
  EXPECT_DOUBLE_EQ(j["faces"][0]["curvesPerVertex"]["mean"].get<double>(), 1.25);
  EXPECT_EQ(j["faces"][0]["wallNodesWithinTolerance"], 3);
  EXPECT_EQ(j["totals"]["wallNodes"], 6);
  EXPECT_EQ(j["totals"]["prunedCurves"], 1);
  EXPECT_EQ(j["totals"]["prisms"], 7);
  EXPECT_DOUBLE_EQ(j["tolerance"].get<double>(), 0.2);

  // Merged into another report under "layers", keeping its keys.
  const auto merged = nlohmann::json::parse(layers::addLayersToJson("{\"counts\": {\"tet\": 3}}", rep));
  EXPECT_EQ(merged["counts"]["tet"], 3);
  EXPECT_EQ(merged["layers"]["totals"]["wallNodes"], 6);
  galm::testing::expectErrorOfKind(
      [&] { (void)(layers::addLayersToJson("[1, 2]", rep)); }, galm::ErrorKind::Internal);

  const std::string text = layers::toText(rep);
  EXPECT_NE(text.find("layers: 2 layered face uses, 3 triangles, 7 prisms, 24 layer tets"),
            std::string::npos);
  EXPECT_NE(text.find("wall"), std::string::npos);
  EXPECT_NE(text.find("0.009/0.0105/0.0125"), std::string::npos);
  EXPECT_NE(text.find("75.0% (3/4)"), std::string::npos);
  EXPECT_NE(text.find("83.3% (5 of 6)"), std::string::npos);
  EXPECT_NE(text.find("1 pruned"), std::string::npos);
}

// A face use without any layer: no first height or total (NaN, null in JSON), coverage 0.
TEST(LayerReport, CurvesWithoutLayersHaveNoHeights) {
  HandMade h;
  auto& r = h.result;
  r.faceUses.resize(1);  // only T0 of face 0
  for (int c : {0, 1, 2}) {
    r.curves[c].nodes.resize(1);
    r.curves[c].classification.resize(1);
  }
  const layers::LayerReport rep = layers::makeLayerReport(r, h.mesh, h.model);
  ASSERT_EQ(rep.faces.size(), 1u);
  EXPECT_TRUE(std::isnan(rep.faces[0].first.min));
  EXPECT_EQ(rep.faces[0].count.max, 0);
  EXPECT_EQ(rep.faces[0].coverage, 0);
  EXPECT_EQ(rep.faces[0].wallNodesWithinTolerance, 0);
  const auto j = nlohmann::json::parse(layers::toJson(rep));
  EXPECT_TRUE(j["faces"][0]["achieved"]["first"]["min"].is_null());
}

// A real run: layers on the sphere of a sphere in a box, through the pipeline.
TEST(LayerReport, SphereInBoxMeetsTheRequest) {
  model::Model m = model::makeSphereInBox(1.0, 3.0);
  driver::PipelineOptions opt;
  opt.strictLayers = true;
  opt.surface.size = 0.3;
  opt.attributes = std::make_shared<const attrib::AttributeSet>(attrib::parseAttributes(R"(
faces:
  - select: {inside: [-1.01, -1.01, -1.01, 1.01, 1.01, 1.01]}
    layers: {first: 0.01, ratio: 1.2, count: 5}
)",
                                                                                        "report.yaml", m));
  const driver::PipelineResult res = driver::runPipeline(m, opt);
  ASSERT_TRUE(res.layerReport.has_value());
  const layers::LayerReport& rep = *res.layerReport;
  ASSERT_FALSE(rep.faces.empty());
  int triangles = 0;
  for (const layers::FaceLayerReport& f : rep.faces) {
    EXPECT_LT(m.centroid(EntityId{2, f.use.face}).norm(), 1.5) << f.name;  // sphere faces only
    triangles += f.triangles;
    EXPECT_NEAR(f.requestedFirst, 0.01, 1e-12);
    EXPECT_EQ(f.requestedCount, 5);
    EXPECT_NEAR(f.first.min, f.requestedFirst, 0.01 * f.requestedFirst) << f.name;
    EXPECT_NEAR(f.first.max, f.requestedFirst, 0.01 * f.requestedFirst) << f.name;
    EXPECT_NEAR(f.total.median, f.requestedTotal, 0.01 * f.requestedTotal) << f.name;
    EXPECT_EQ(f.count.min, 5);
    EXPECT_EQ(f.count.max, 5);
    EXPECT_DOUBLE_EQ(f.coverage, 1.0) << f.name;
    EXPECT_DOUBLE_EQ(f.firstHeightShare, 1.0) << f.name;
    EXPECT_EQ(f.curvesPerVertex.min, 1);
    EXPECT_EQ(f.curvesPerVertex.max, 1);
    EXPECT_GT(f.area, 0);
  }
  EXPECT_EQ(triangles, rep.layeredTriangles);
  EXPECT_EQ(rep.prisms, 5 * rep.layeredTriangles);
  EXPECT_EQ(rep.prisms, res.prisms);
  EXPECT_DOUBLE_EQ(rep.coverage, 1.0);
  EXPECT_GE(rep.firstHeightShare, 0.95);  // the done-when metric
  EXPECT_EQ(rep.wallNodesWithinTolerance, rep.wallNodes);
  EXPECT_EQ(rep.counts.growthCurves, rep.wallNodes);  // one curve per wall node, no blends
  // The sphere's area, up to its chords.
  EXPECT_NEAR(rep.area, 4 * M_PI, 0.05 * 4 * M_PI);
}
