// Boundary layers with several growth curves per vertex on models built in code (thesis
// 5.5, 7.7-7.9, Fig. 7.15, ch. 6): a cube in a box (convex edges and corners: edge and
// vertex blends), a notched cube (a concave edge: crossover repaired), layers ended at a
// face without layers, and transitions between faces with different layer counts.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>
#include <set>
#include <string>

#include "attrib/AttributeSet.h"
#include "common/Predicates.h"
#include "common/Thresholds.h"
#include "driver/Pipeline.h"
#include "layers/LayerGrowth.h"
#include "mesh/Quality.h"
#include "mesh/Verify.h"
#include "model/Construct.h"
#include "surface/SurfaceMesher.h"

using namespace galm;
using mesh::Topo;

namespace {

constexpr double kHalfWidth = 3.0;

// What every layered mesh must satisfy, and its layer tets' worst dihedral angle.
struct MeshFacts {
  int inverted = 0;
  int layerTets = 0;
  double maxLayerDihedral = 0;
  double maxDihedral = 0;
  double volume = 0;
};

MeshFacts factsOf(const driver::PipelineResult& r) {
  MeshFacts f;
  for (mesh::Entity t : r.mesh.entities(3)) {
    auto v = r.mesh.vertices(t);
    const Vec3 &a = r.mesh.point(v[0]), &b = r.mesh.point(v[1]), &c = r.mesh.point(v[2]),
               &d = r.mesh.point(v[3]);
    if (orient3d(a, b, c, d) <= 0) ++f.inverted;
    f.volume += tetVolume(a, b, c, d);
    double angles[6];
    mesh::tetDihedralAngles(a, b, c, d, angles);
    const double worst = *std::max_element(angles, angles + 6);
    f.maxDihedral = std::max(f.maxDihedral, worst);
    if (t.index < int(r.layerOfTet.size()) && r.layerOfTet[t.index] >= 0) {
      ++f.layerTets;
      f.maxLayerDihedral = std::max(f.maxLayerDihedral, worst);
    }
  }
  return f;
}

void expectValid(const driver::PipelineResult& r, const model::Model& m, const char* what) {
  const mesh::VerifyReport report = mesh::verify(r.mesh);
  EXPECT_TRUE(report.ok()) << what << ": " << report.summary();
  const auto problems = driver::checkAgainstModel(r.mesh, m);
  EXPECT_TRUE(problems.empty()) << what << ": " << (problems.empty() ? "" : problems.front());
  const MeshFacts f = factsOf(r);
  EXPECT_EQ(f.inverted, 0) << what;
  EXPECT_GT(f.layerTets, 0) << what;
  EXPECT_LT(f.maxLayerDihedral, kLayerMaxDihedralDeg) << what;  // the prism validity bound (6.2.3)
  const double cad = m.measure(EntityId{3, 0});
  EXPECT_NEAR(f.volume, cad, 0.01 * cad) << what;
}

driver::PipelineResult meshWith(const model::Model& m, const std::string& yaml, double size,
                                layers::LayerResult* grown = nullptr) {
  driver::PipelineOptions opt;
  opt.strictLayers = true;
  opt.surface.size = size;
  opt.attributes = std::make_shared<const attrib::AttributeSet>(
      attrib::parseAttributes(yaml, "blends.yaml", m));
  driver::PipelineResult r = driver::runPipeline(m, opt);
  (void)grown;
  return r;
}

// The layer stage alone on a surface mesh, with the specs of an attribute text.
layers::LayerResult growOn(const model::Model& m, const std::string& yaml, double size,
                           mesh::Mesh& mesh) {
  surface::SurfaceOptions so;
  so.size = size;
  mesh = surface::meshSurface(m, so);
  static std::unique_ptr<attrib::AttributeSet> set;
  set = std::make_unique<attrib::AttributeSet>(attrib::parseAttributes(yaml, "blends.yaml", m));
  return layers::growLayers(mesh, m, layers::layerSpecsOf(*set));
}

const char* kCubeLayers = R"(
faces:
  - select: {inside: [-1.01, -1.01, -1.01, 1.01, 1.01, 1.01]}
    layers: {first: 0.01, ratio: 1.2, count: 5}
)";

bool isCorner(const Vec3& p) {
  return std::abs(std::abs(p.x()) - 1) < 1e-9 && std::abs(std::abs(p.y()) - 1) < 1e-9 &&
         std::abs(std::abs(p.z()) - 1) < 1e-9;
}

}  // namespace

// A cube seen from outside: three curves at every corner, two along every edge, edge blends
// along the twelve edges and a vertex blend at each corner; the prisms themselves stay
// right prisms (Netgen's invariant: one per layer per wall triangle).
TEST(LayerBlends, CubeInBoxGrowthCurvesAndBlends) {
  model::Model m = model::makeCubeInBox(1.0, kHalfWidth);
  mesh::Mesh mesh;
  const layers::LayerResult r = growOn(m, kCubeLayers, 0.25, mesh);
  int corners = 0;
  for (size_t c = 0; c < r.curves.size(); ++c) {
    if (r.isBlendCurve[c]) continue;
    const Vec3& p = r.curves[c].nodes.front();
    if (isCorner(p)) {
      EXPECT_EQ(r.curvesAtBase[c], 3);
      ++corners;
    }
    // Nothing was shrunk on a cube: every curve has the requested first height.
    ASSERT_EQ(r.curves[c].layerCount(), 5);
    EXPECT_NEAR((r.curves[c].nodes[1] - p).norm(), 0.01, 0.01 * 0.01);
  }
  EXPECT_EQ(corners, 8 * 3);
  EXPECT_EQ(r.counts.vertexBlends, 8);
  EXPECT_GT(r.counts.edgeBlends, 12);
  EXPECT_GT(r.counts.blendCurves, 0);  // 90-degree gaps get an extra curve (60-degree sectors)
  EXPECT_EQ(r.counts.shrunkCurves + r.counts.prunedCurves, 0);
  EXPECT_EQ(r.prisms, 5 * r.layeredTriangles);
  EXPECT_EQ(r.counts.transitionCells, 0);
  for (mesh::Entity t : mesh.entities(3)) {
    auto v = mesh.vertices(t);
    EXPECT_GT(orient3d(mesh.point(v[0]), mesh.point(v[1]), mesh.point(v[2]), mesh.point(v[3])), 0);
  }
}

TEST(LayerBlends, CubeInBoxEndToEnd) {
  model::Model m = model::makeCubeInBox(1.0, kHalfWidth);
  expectValid(meshWith(m, kCubeLayers, 0.25), m, "cube in box");
}

// The notch's bottom edge is concave seen from the fluid: its curves lean over the
// neighbouring ones, whose prisms cross over (Fig. 6.2) until repaired.
TEST(LayerBlends, NotchedCubeCrossoverIsRepaired) {
  model::Model m = model::makeNotchedCubeInBox(1.0, 0.8, kHalfWidth);
  const char* yaml = R"(
faces:
  - select: {inside: [-1.01, -1.01, -1.01, 1.01, 1.01, 1.01]}
    layers: {first: 0.02, total: 0.3, count: 5}
)";
  mesh::Mesh mesh;
  const layers::LayerResult r = growOn(m, yaml, 0.1, mesh);
  EXPECT_GT(r.counts.smoothedCurves + r.counts.shrunkCurves + r.counts.prunedCurves, 0);
  expectValid(meshWith(m, yaml, 0.1), m, "notched cube");
}

// Five faces of the cube with layers, the sixth (z = -1) without: the layers end at its
// edges (Fig. 7.15): curves there carry none and their neighbours transition down.
TEST(LayerBlends, LayersEndAtAFaceWithoutLayers) {
  model::Model m = model::makeCubeInBox(1.0, kHalfWidth);
  const char* yaml = R"(
faces:
  - select: {inside: [-1.01, -1.01, -0.99, 1.01, 1.01, 1.01]}
    layers: {first: 0.01, ratio: 1.2, count: 5}
)";
  mesh::Mesh mesh;
  const layers::LayerResult r = growOn(m, yaml, 0.25, mesh);
  EXPECT_GT(r.counts.endedCurves, 0);
  EXPECT_GT(r.counts.transitionCells, 0);
  for (const layers::GrowthCurve& c : r.curves) {
    if (std::abs(c.nodes.front().z() + 1) < 1e-9) {
      EXPECT_EQ(c.layerCount(), 0);
    }
  }
  expectValid(meshWith(m, yaml, 0.25), m, "cube with an unlayered face");
}

// One face with 2 layers, the others with 5: transition cells of both types between them.
TEST(LayerBlends, TransitionsBetweenLayerCounts) {
  model::Model m = model::makeCubeInBox(1.0, kHalfWidth);
  const char* yaml = R"(
faces:
  - select: {inside: [-1.01, -1.01, -1.01, 1.01, 1.01, 1.01]}
    layers: {first: 0.01, ratio: 1.2, count: 5}
  - select: {inside: [-1.01, -1.01, 0.99, 1.01, 1.01, 1.01]}
    layers: {first: 0.01, ratio: 1.2, count: 2}
)";
  mesh::Mesh mesh;
  const layers::LayerResult r = growOn(m, yaml, 0.25, mesh);
  // Across the top face's edges a column has one or two curves with 2 layers among curves
  // with 5: both types of 7.8 in the three layers between.
  EXPECT_GT(r.counts.transitionsTypeI, 0) << "no transition with two clamped curves (one tet)";
  EXPECT_GT(r.counts.transitionsTypeII, 0) << "no transition with one clamped curve (a pyramid)";
  expectValid(meshWith(m, yaml, 0.25), m, "cube with two layer counts");
}
