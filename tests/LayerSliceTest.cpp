// The first end-to-end boundary layer (thesis ch. 4, 7.1, 7.7): layers grown from a sphere
// into the fluid of a box, prisms split into tets, TetGen in the cavity above the layers.
#include <gtest/gtest.h>

#include "common/Thresholds.h"

#include <algorithm>
#include <cmath>
#include <memory>
#include <set>
#include <string>
#include <vector>

#include "attrib/AttributeSet.h"
#include "common/Error.h"
#include "common/Predicates.h"
#include "driver/Pipeline.h"
#include "layers/LayerGrowth.h"
#include "mesh/Quality.h"
#include "mesh/Verify.h"
#include "model/Construct.h"
#include "surface/SurfaceMesher.h"

using namespace galm;
using mesh::Topo;

namespace {

constexpr double kRadius = 1.0, kHalfWidth = 3.0, kSize = 0.3;
constexpr double kFirst = 0.01, kRatio = 1.2;
constexpr int kCount = 5;

// Layers on the sphere's face uses only (the sphere's faces lie in [-1, 1]^3).
const char* kSphereLayers = R"(
faces:
  - select: {inside: [-1.01, -1.01, -1.01, 1.01, 1.01, 1.01]}
    layers: {first: 0.01, ratio: 1.2, count: 5}
)";

// Model faces whose centroid is near the origin: the sphere's (the box faces' are at 3).
std::set<int> innerFaces(const model::Model& model) {
  std::set<int> faces;
  for (int f = 0; f < model.count(2); ++f)
    if (model.centroid(EntityId{2, f}).norm() < 0.5 * kHalfWidth) faces.insert(f);
  return faces;
}

attrib::LayerStack constantStack() {
  attrib::LayerParams p;
  p.first = kFirst;
  p.ratio = kRatio;
  p.count = kCount;
  return attrib::resolveLayers(p);
}

driver::PipelineResult meshWithLayers(const model::Model& model, const char* attributes,
                                      bool strict = true) {
  driver::PipelineOptions opt;
  opt.strictLayers = strict;
  opt.surface.size = kSize;
  opt.attributes = std::make_shared<const attrib::AttributeSet>(
      attrib::parseAttributes(attributes, "slice.yaml", model));
  return driver::runPipeline(model, opt);
}

}  // namespace

TEST(LayerSlice, SphereInBoxModel) {
  model::Model m = model::makeSphereInBox(kRadius, kHalfWidth);
  EXPECT_EQ(m.count(3), 1);
  EXPECT_FALSE(innerFaces(m).empty());
  EXPECT_EQ(int(innerFaces(m).size()) + 6, m.count(2));
  const double cad = 8 * kHalfWidth * kHalfWidth * kHalfWidth - 4.0 / 3.0 * M_PI;
  EXPECT_NEAR(m.measure(EntityId{3, 0}), cad, 1e-6 * cad);
}

// The stage itself, with a constant spec: growth curves and their first node.
TEST(LayerSlice, GrowthCurvesHaveTheFirstHeight) {
  model::Model m = model::makeSphereInBox(kRadius, kHalfWidth);
  surface::SurfaceOptions so;
  so.size = kSize;
  mesh::Mesh mesh = surface::meshSurface(m, so);
  const std::set<int> sphere = innerFaces(m);
  const attrib::LayerStack stack = constantStack();
  layers::LayerSpecSource specs = [&](FaceUse use,
                                      const Vec3&) -> std::optional<attrib::LayerStack> {
    if (!sphere.count(use.face) || !m.regionOf(use)) return std::nullopt;
    return stack;
  };
  int sphereTriangles = 0;
  std::set<int> sphereVertices;
  for (mesh::Entity t : mesh.entities(2))
    if (mesh.classification(t).dim == 2 && sphere.count(mesh.classification(t).tag)) {
      ++sphereTriangles;
      for (mesh::Entity v : mesh.vertices(t)) sphereVertices.insert(v.index);
    }
  layers::LayerResult r = layers::growLayers(mesh, m, specs);
  EXPECT_EQ(r.layeredTriangles, sphereTriangles);
  EXPECT_EQ(r.prisms, kCount * sphereTriangles);
  EXPECT_EQ(r.layerTets, 3 * r.prisms);
  EXPECT_EQ(int(r.exposed.size()), sphereTriangles);
  ASSERT_EQ(r.curves.size(), sphereVertices.size());
  double worst = 0, worstSurface = 0;
  for (const layers::GrowthCurve& c : r.curves) {
    ASSERT_EQ(c.layerCount(), kCount);
    EXPECT_TRUE(sphereVertices.count(c.base.index));
    EXPECT_TRUE(c.isInterior());
    const Vec3 step = c.nodes[1] - c.nodes[0];
    worst = std::max(worst, std::abs(step.norm() - kFirst) / kFirst);
    // Base vertices lie on the sphere, so node 1's distance from it is |p| - r.
    worstSurface = std::max(worstSurface, std::abs(c.nodes[1].norm() - kRadius - kFirst) / kFirst);
    EXPECT_NEAR(c.nodes.back().norm() - kRadius, stack.total, 0.01 * stack.total);
  }
  EXPECT_LT(worst, 0.01);
  EXPECT_LT(worstSurface, 0.01);
  // Every layer tet is positive and tagged with its layer; each layer has one tet in three.
  std::vector<int> perLayer(kCount, 0);
  for (mesh::Entity t : mesh.entities(3)) {
    auto v = mesh.vertices(t);
    EXPECT_GT(orient3d(mesh.point(v[0]), mesh.point(v[1]), mesh.point(v[2]), mesh.point(v[3])), 0);
    ASSERT_LT(t.index, int(r.layerOfTet.size()));
    ASSERT_GE(r.layerOfTet[t.index], 0);
    ++perLayer[r.layerOfTet[t.index]];
  }
  for (int k = 0; k < kCount; ++k) EXPECT_EQ(perLayer[k], 3 * sphereTriangles) << "layer " << k;
}

TEST(LayerSlice, SphereInBoxEndToEnd) {
  model::Model m = model::makeSphereInBox(kRadius, kHalfWidth);
  driver::PipelineResult r = meshWithLayers(m, kSphereLayers);
  const mesh::Mesh& mesh = r.mesh;
  const mesh::VerifyReport report = mesh::verify(mesh);
  EXPECT_TRUE(report.ok()) << report.summary();
  const auto problems = driver::checkAgainstModel(mesh, m);
  EXPECT_TRUE(problems.empty()) << (problems.empty() ? "" : problems.front());

  // Netgen's invariant: one prism per layer per wall triangle, three tets per prism.
  const std::set<int> sphere = innerFaces(m);
  int sphereTriangles = 0;
  for (mesh::Entity t : mesh.entities(2))
    if (mesh.classification(t).dim == 2 && sphere.count(mesh.classification(t).tag))
      ++sphereTriangles;
  EXPECT_GT(sphereTriangles, 100);
  EXPECT_EQ(r.prisms, kCount * sphereTriangles);
  int layerTets = 0, inverted = 0;
  double maxLayerDihedral = 0, volume = 0;
  for (mesh::Entity t : mesh.entities(3)) {
    auto v = mesh.vertices(t);
    const Vec3 &a = mesh.point(v[0]), &b = mesh.point(v[1]), &c = mesh.point(v[2]),
               &d = mesh.point(v[3]);
    if (orient3d(a, b, c, d) <= 0) ++inverted;
    volume += tetVolume(a, b, c, d);
    if (t.index < int(r.layerOfTet.size()) && r.layerOfTet[t.index] >= 0) {
      ++layerTets;
      EXPECT_LT(r.layerOfTet[t.index], kCount);
      double angles[6];
      mesh::tetDihedralAngles(a, b, c, d, angles);
      maxLayerDihedral = std::max(maxLayerDihedral, *std::max_element(angles, angles + 6));
    }
  }
  EXPECT_EQ(layerTets, 3 * r.prisms);
  EXPECT_EQ(inverted, 0);
  EXPECT_LE(maxLayerDihedral, kLayerMaxDihedralDeg);  // the layers' bound (Thresholds.h)
  const double cad = m.measure(EntityId{3, 0});
  EXPECT_NEAR(volume, cad, 0.01 * cad);
  EXPECT_GT(mesh.count(Topo::Tet), layerTets);  // the cavity was filled too
}

// Convex edges need blends (ch. 6): a clear Meshing error, no mesh.
// Without layer specifications the pipeline is the plain volume fill.
TEST(LayerSlice, NoLayersMeansNoLayerTets) {
  model::Model m = model::makeSphereInBox(kRadius, kHalfWidth);
  driver::PipelineOptions opt;
  opt.surface.size = 0.6;
  driver::PipelineResult r = driver::runPipeline(m, opt);
  EXPECT_TRUE(driver::checkAgainstModel(r.mesh, m).empty());
  EXPECT_EQ(r.prisms, 0);
  EXPECT_TRUE(r.layerOfTet.empty());
}
