// Layers that meet faces without layers (thesis 5.6, 7.6; issue 17), on models built in
// code: a box standing on a floor, a cylinder through a box at 90 and 60 degrees, a pipe
// with inlet and outlet, two regions with layers on both sides of their interface. Each
// runs the whole pipeline (which throws unless the mesh is valid, conforming and every
// boundary triangle classified on its face with the tets of the face's regions); then
//  - the growth curves at every junction are boundary curves on the face without layers,
//    their nodes on that face at the spec's heights (growLayers on the same surface mesh);
//  - independently of the layer code, at the wall vertices on the junction edges the first
//    layer height (the distance to the nearest edge-connected vertex off the layered
//    faces) is the requested one within 20%.
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <memory>
#include <set>
#include <string>
#include <thread>

#include "attrib/AttributeSet.h"
#include "common/Error.h"
#include "common/Parallel.h"
#include "driver/Pipeline.h"
#include "layers/LayerGrowth.h"
#include "layers/LayerReport.h"
#include "layers/RetriangulatedSurface.h"
#include "mesh/Quality.h"
#include "model/Construct.h"
#include "surface/SurfaceMesher.h"
#include "FirstHeights.h"

using namespace galm;

namespace {

constexpr double kFirst = 0.01;  // the first layer height every case asks for

// Faces whose centroid satisfies `pick`.
std::set<int> facesWhere(const model::Model& m, const std::function<bool(const Vec3&)>& pick) {
  std::set<int> out;
  for (int f = 0; f < m.count(2); ++f)
    if (pick(m.centroid(EntityId{2, f}))) out.insert(f);
  return out;
}

// An attribute file with 5 geometric layers from kFirst on the listed faces.
std::string layersOn(const std::set<int>& faces, int count = 5) {
  std::string yaml = "faces:\n";
  for (int f : faces)
    yaml += "  - select: " + std::to_string(f) + "\n    layers: {first: " + std::to_string(kFirst) +
            ", ratio: 1.2, count: " + std::to_string(count) + "}\n";
  return yaml;
}

// The five faces (sides and top) of the box of makeBoxOnFloor(a, 0.4, h).
std::set<int> boxFaces(const model::Model& m, double a, double h) {
  return facesWhere(m, [&](const Vec3& c) {
    return std::abs(c.x()) <= a + 1e-9 && std::abs(c.y()) <= a + 1e-9 && c.z() > -h + 1e-9 &&
           c.z() < -h + 0.4 + 1e-9;
  });
}

struct JunctionRun {
  driver::PipelineResult result;
  layers::LayerResult layers;  // growLayers on the same surface mesh, for its curves
};

JunctionRun meshWithLayers(const model::Model& m, const std::set<int>& layered, double size,
                           bool scaleInvariant = false) {
  driver::PipelineOptions opt;
  opt.surface.size = size;
  opt.surface.scaleInvariant = opt.volume.scaleInvariant = scaleInvariant;
  opt.attributes = std::make_shared<const attrib::AttributeSet>(
      attrib::parseAttributes(layersOn(layered), "case.yaml", m));
  JunctionRun run;
  run.result = driver::runPipeline(m, opt);  // strict layers by default; throws if invalid
  EXPECT_TRUE(run.result.layerReport.has_value());
  if (run.result.layerReport && getenv("GALM_TEST_VERBOSE"))
    std::cout << layers::toText(*run.result.layerReport);
  // The curves, from the same surface options (no volume refinement happened if the
  // report's surface sizes are unchanged: meshSurface is deterministic).
  mesh::Mesh surface = surface::meshSurface(m, run.result.surface);
  run.layers = layers::growLayers(surface, m, layers::layerSpecsOf(*opt.attributes));
  return run;
}

// Every junction curve is a boundary curve on its face: nodes on the face, at the spec's
// heights within 1%; returns how many there are.
int expectBoundaryCurvesOnTheirFaces(const model::Model& m, const layers::LayerResult& r) {
  int n = 0;
  for (size_t c = 0; c < r.curves.size(); ++c) {
    if (r.junction[c] < 0) continue;
    EXPECT_EQ(r.junction[c], int(layers::JunctionCheck::Accepted))
        << "curve at " << r.curves[c].nodes[0].transpose() << ": "
        << layers::nameOf(layers::JunctionCheck(r.junction[c]));
    const layers::GrowthCurve& curve = r.curves[c];
    if (curve.layerCount() == 0) continue;
    ++n;
    const std::vector<double> heights = r.requested[c].heights();
    for (int k = 1; k <= curve.layerCount(); ++k) {
      // On the face, or on a model edge of it (a corner between two faces without layers).
      const EntityId on = curve.classification[size_t(k)];
      EXPECT_TRUE(on.dim == 2 || on.dim == 1);
      EXPECT_TRUE(layers::inClosureOfFace(m, on, r.junctionFace[c]));
      const Vec3& p = curve.nodes[size_t(k)];
      const double off = on.dim == 2 ? m.closestPointOnFace(on.tag, p).distance
                                     : m.closestPointOnEdge(on.tag, p).distance;
      EXPECT_LT(off, 1e-6 * heights.back());
      if (k == 1) {
        EXPECT_NEAR((p - curve.nodes[0]).norm(), heights[0], 0.01 * heights[0]);
      }
    }
  }
  return n;
}

void expectFirstHeights(const driver::PipelineResult& r, const model::Model& m,
                        const std::set<int>& layered, double junctionShare, double wallShare) {
  const firstheights::FirstHeights h = firstheights::measure(r.mesh, m, layered, kFirst);
  ASSERT_GT(h.junctionVertices, 0);
  EXPECT_GE(h.junctionWithin, junctionShare * h.junctionVertices)
      << h.junctionWithin << " of " << h.junctionVertices << " junction wall vertices";
  EXPECT_GE(h.wallWithin, wallShare * h.wallVertices)
      << h.wallWithin << " of " << h.wallVertices << " wall vertices";
}

int junctionCount(const layers::LayerReport& report, layers::JunctionCheck check) {
  int n = 0;
  for (const layers::JunctionReport& j : report.junctions) n += j.byCheck[size_t(check)];
  return n;
}

}  // namespace

// A box on a floor, layers on the box only: the floor carries them around its foot. At
// every vertex of the foot's square one curve per box side it borders (two at the four
// corners), all on the floor; the floor is retriangulated around them.
TEST(LayerJunction, BoxOnAFloorGrowsItsLayersOntoTheFloor) {
  const double h = 1.0, a = 0.3;
  const model::Model m = model::makeBoxOnFloor(a, 0.4, h);
  const std::set<int> box = boxFaces(m, a, h);
  ASSERT_EQ(box.size(), 5u);
  const JunctionRun run = meshWithLayers(m, box, 0.1);
  const layers::LayerReport& report = *run.result.layerReport;
  // Exact counts: every vertex on the foot's square borders the floor through one subset,
  // the corners through two (a convex edge splits them).
  std::set<int> bases;
  for (size_t c = 0; c < run.layers.curves.size(); ++c)
    if (run.layers.junction[c] >= 0) bases.insert(run.layers.curves[c].base.index);
  const int footVertices = int(bases.size());
  EXPECT_GE(footVertices, 24);  // the 2.4 perimeter at size 0.1
  EXPECT_EQ(junctionCount(report, layers::JunctionCheck::Accepted), footVertices + 4);
  EXPECT_EQ(report.counts.endedCurves, 0);
  EXPECT_EQ(report.counts.retriangulatedFaces, 1);
  EXPECT_TRUE(report.peeledFaces.empty());
  EXPECT_EQ(expectBoundaryCurvesOnTheirFaces(m, run.layers), footVertices + 4);
  expectFirstHeights(run.result, m, box, 0.95, 0.98);
}

// The growth curves are made in parallel (each subset's stack, direction and junction
// choice at once); a stack that cannot be given at some vertices must still name the
// first of them, in the order of the vertices, whatever the thread count.
TEST(LayerJunction, AStackThatCannotBeGivenNamesTheSameVertexOnAnyThreadCount) {
  const double h = 1.0, a = 0.3;
  const model::Model m = model::makeBoxOnFloor(a, 0.4, h);
  const std::set<int> box = boxFaces(m, a, h);
  ASSERT_EQ(box.size(), 5u);
  surface::SurfaceOptions so;
  so.size = 0.04;  // some thousand subsets: several parallel chunks of them
  const mesh::Mesh surface = surface::meshSurface(m, so);
  // Layers on the box; none where x > 0.05 and z above -h + 0.3: no face's centroid is
  // there (so every box face is layered), but many mesh vertices are, on three faces.
  auto fails = [&](const Vec3& x) { return x.x() > 0.05 && x.z() > -h + 0.3; };
  // The first vertex (by index: the curves' order) where it fails answers last, so that on
  // several threads the others fail first.
  Vec3 first(0, 0, 0);
  auto onBox = [&](mesh::Entity v) {
    for (mesh::Entity t : surface.computeAdjacent(v, 2))
      if (box.count(surface.classification(t).tag)) return true;
    return false;
  };
  for (mesh::Entity v : surface.entities(0))
    if (fails(surface.point(v)) && onBox(v)) {
      first = surface.point(v);
      break;
    }
  ASSERT_TRUE(fails(first));
  const attrib::LayerStack stack = attrib::resolveLayers(attrib::LayerParams{kFirst, {}, 1.2, 5.0});
  const layers::LayerSpecSource specs = [&](FaceUse use, const Vec3& x) -> std::optional<attrib::LayerStack> {
    if (!box.count(use.face)) return std::nullopt;
    if (!fails(x)) return stack;
    if (x == first) std::this_thread::sleep_for(std::chrono::milliseconds(50));
    return attrib::LayerStack{};
  };
  std::vector<std::string> messages;
  for (int threads : {1, 2, 4}) {
    setThreadCount(threads);
    mesh::Mesh copy = surface;
    try {
      layers::growLayers(copy, m, specs);
      ADD_FAILURE() << "a stack of no layers on a layered face is an error";
    } catch (const Error& e) {
      messages.push_back(e.what());
    }
  }
  setThreadCount(0);
  ASSERT_EQ(messages.size(), 3u);
  char at[96];
  std::snprintf(at, sizeof at, "(%.6g, %.6g, %.6g)", first.x(), first.y(), first.z());
  EXPECT_NE(messages[0].find(std::string("has layers but none are given at ") + at), std::string::npos)
      << messages[0];
  EXPECT_EQ(messages[1], messages[0]) << "2 threads";
  EXPECT_EQ(messages[2], messages[0]) << "4 threads";
}

// A cylinder through the floor and the top of a box, at 90 degrees and at 60: layers on
// the cylinder run onto both, on the acute and the obtuse side of the tilted one alike.
class CylinderThroughPlane : public ::testing::TestWithParam<double> {};

TEST_P(CylinderThroughPlane, LayersRunOntoThePlanesItPierces) {
  const double h = 1.0, r = 0.25;
  const model::Model m = model::makeCylinderThroughBox(r, GetParam(), h);
  const std::set<int> cylinder =
      facesWhere(m, [&](const Vec3& c) { return std::abs(c.x()) < 0.9 * h && std::abs(c.y()) < 0.9 * h &&
                                               std::abs(c.z()) < 0.5 * h; });
  ASSERT_EQ(cylinder.size(), 1u);
  const JunctionRun run = meshWithLayers(m, cylinder, 0.1);
  const layers::LayerReport& report = *run.result.layerReport;
  EXPECT_EQ(report.counts.endedCurves, 0);
  EXPECT_EQ(report.counts.retriangulatedFaces, 2);
  EXPECT_GT(expectBoundaryCurvesOnTheirFaces(m, run.layers), 2 * 20);
  expectFirstHeights(run.result, m, cylinder, 0.95, 0.98);
}

INSTANTIATE_TEST_SUITE_P(At90And60Degrees, CylinderThroughPlane, ::testing::Values(0.0, 30.0));

// A pipe (the fluid inside a cylinder) with its inlet and outlet disks without layers: the
// wall's layers reach both disks, which are retriangulated inside their rims.
TEST(LayerJunction, PipeLayersReachItsInletAndOutlet) {
  const model::Model m = model::makeCylinder(0.5, 2.0);
  const std::set<int> wall = facesWhere(m, [&](const Vec3& c) {
    return std::abs(c.z() - 1.0) < 0.5;  // the lateral face's centroid is at mid-height
  });
  ASSERT_EQ(wall.size(), 1u);
  const JunctionRun run = meshWithLayers(m, wall, 0.15);
  const layers::LayerReport& report = *run.result.layerReport;
  EXPECT_EQ(report.counts.endedCurves, 0);
  EXPECT_EQ(report.counts.retriangulatedFaces, 2);
  EXPECT_GT(expectBoundaryCurvesOnTheirFaces(m, run.layers), 2 * 16);
  expectFirstHeights(run.result, m, wall, 0.95, 0.98);
}

// Two regions stacked on an interface face with layers on both of its uses: each side's
// layers run onto the outer faces of its own region, so both regions' side faces are
// retriangulated around them.
TEST(LayerJunction, InterfaceLayeredOnBothSidesGrowsOntoEachRegionsOuterFaces) {
  const model::Model m = model::makeStackedBoxes(Vec3(-1, -1, -1), Vec3(1, 1, 1), 0.0);
  const std::set<int> interface = facesWhere(m, [](const Vec3& c) { return std::abs(c.z()) < 1e-9; });
  ASSERT_EQ(interface.size(), 1u);
  ASSERT_EQ(m.faceType(*interface.begin()), model::FaceType::Interface);
  const JunctionRun run = meshWithLayers(m, interface, 0.2);
  const layers::LayerReport& report = *run.result.layerReport;
  ASSERT_EQ(report.faces.size(), 2u);  // both uses
  EXPECT_EQ(report.counts.endedCurves, 0);
  // The four side faces of each region carry the layers of their own region's side.
  EXPECT_EQ(report.counts.retriangulatedFaces, 8);
  // Per region, the interface's rim of 8 at size 0.2: 40 wall vertices, each with one
  // curve on a side face, or on the vertical model edge at the four corners (7.2).
  EXPECT_EQ(expectBoundaryCurvesOnTheirFaces(m, run.layers), 2 * 40);
  int onEdges = 0;
  for (const layers::GrowthCurve& c : run.layers.curves)
    onEdges += c.layerCount() > 0 && c.classification[1].dim == 1;
  EXPECT_EQ(onEdges, 2 * 4);
  expectFirstHeights(run.result, m, interface, 0.95, 0.98);
}

// A body cut by a block interface: a cylinder through two stacked regions, its wall one
// face in each. Where the two walls meet the interface face, their curves on it are one
// curve shared by both regions, so the layers run on through the interface; the interface
// is retriangulated with layer faces that have layer tets on both sides.
TEST(LayerJunction, LayersOfABodyCutByAnInterfaceContinueAcrossIt) {
  const double h = 1.0, r = 0.3;
  const model::Model m = model::makeCylinderThroughStackedBoxes(r, h);
  ASSERT_EQ(m.count(3), 2);
  const std::set<int> wall = facesWhere(m, [&](const Vec3& c) {
    return std::abs(c.x()) < 0.9 * h && std::abs(c.y()) < 0.9 * h && std::abs(c.z()) > 1e-9 &&
           std::abs(c.z()) < 0.9 * h;
  });
  ASSERT_EQ(wall.size(), 2u);
  const JunctionRun run = meshWithLayers(m, wall, 0.1);
  const layers::LayerReport& report = *run.result.layerReport;
  EXPECT_EQ(report.counts.endedCurves, 0);
  // Floor, top and the interface.
  EXPECT_EQ(report.counts.retriangulatedFaces, 3);
  int shared = 0, atInterface = 0;
  int interfaceFace = -1;
  for (int f = 0; f < m.count(2); ++f)
    if (m.faceType(f) == model::FaceType::Interface) interfaceFace = f;
  ASSERT_GE(interfaceFace, 0);
  for (size_t c = 0; c < run.layers.curves.size(); ++c) {
    if (run.layers.junctionFace[c] != interfaceFace) continue;
    ++atInterface;
    shared += run.layers.sharedWith[c] >= 0;
  }
  // Every vertex of the circle has one curve from each region, merged into one.
  EXPECT_GT(atInterface, 2 * 16);
  EXPECT_EQ(2 * shared, atInterface);
  int bothSides = 0;
  for (const auto& [tri, side] : run.layers.footprint) bothSides += side == 0;
  EXPECT_GT(bothSides, 0);
  EXPECT_GT(expectBoundaryCurvesOnTheirFaces(m, run.layers), 2 * 16);
  expectFirstHeights(run.result, m, wall, 0.95, 0.98);
}

// Two block interfaces crossing on the body (x = 0 holds the cylinder's axis, z = 0 cuts it
// across), as in a block-decomposed domain: the curves on the straight lines where x = 0
// meets the wall, and those on the edge where the two interfaces cross, run on the model's
// straight edges, whose re-made chains lie on the hull of each interface's patch; at the two
// points where the lines cross the circle, the walls of all four regions meet. Every
// interface is retriangulated (none is peeled), the curves on them are shared by the
// regions on either side, and the first heights hold.
TEST(LayerJunction, LayersOfABodyCutByTwoCrossingInterfacesContinueAcrossBoth) {
  const double h = 1.0, r = 0.3;
  const model::Model m = model::makeCylinderThroughBoxGrid(r, h);
  ASSERT_EQ(m.count(3), 4);
  std::set<int> wall;  // the cylinder's pieces (four, or more where its seam splits one)
  for (int f = 0; f < m.count(2); ++f) {
    const Vec3 c = m.centroid(EntityId{2, f});
    if (m.faceType(f) != model::FaceType::Interface && std::hypot(c.x(), c.y()) < r &&
        std::abs(c.z()) > 1e-9 && std::abs(c.z()) < 0.9 * h)
      wall.insert(f);
  }
  ASSERT_GE(wall.size(), 4u);
  const JunctionRun run = meshWithLayers(m, wall, 0.1);
  const layers::LayerReport& report = *run.result.layerReport;
  EXPECT_TRUE(report.peeledFaces.empty()) << report.peeledFaces.size() << " faces peeled, the first "
                                          << report.peeledFaces.front().first << ": "
                                          << report.peeledFaces.front().second;
  EXPECT_EQ(report.counts.endedCurves, 0);
  int interfaces = 0;
  for (int f = 0; f < m.count(2); ++f) interfaces += m.faceType(f) == model::FaceType::Interface;
  EXPECT_GE(interfaces, 4);  // x = 0 above and below z = 0, z = 0 on either side of x = 0
  int shared = 0;
  for (size_t c = 0; c < run.layers.curves.size(); ++c) shared += run.layers.sharedWith[c] >= 0;
  EXPECT_GT(shared, 2 * 16);
  int bothSides = 0;
  for (const auto& [tri, side] : run.layers.footprint) bothSides += side == 0;
  EXPECT_GT(bothSides, 0);
  EXPECT_GT(expectBoundaryCurvesOnTheirFaces(m, run.layers), 2 * 16);
  expectFirstHeights(run.result, m, wall, 0.95, 0.98);
}

// Never silently without layers: a layer stage that fails (here a count formula that falls
// below one inside a face, though not at its corners and centroid, where the attribute
// file is checked) is an error naming the face by default; with strictLayers off
// (`--allow-no-layers`) the mesh has no layers and the result says why.
TEST(LayerJunction, AFailedLayerStageIsAnErrorUnlessLayersMayBeMissing) {
  const model::Model m = model::makeCubeInBox(1.0, 3.0);
  const std::set<int> side = facesWhere(m, [](const Vec3& c) { return std::abs(c.x() - 1.0) < 1e-9; });
  ASSERT_EQ(side.size(), 1u);
  const std::string yaml = "faces:\n  - select: " + std::to_string(*side.begin()) +
                           "\n    layers: {first: 0.01, ratio: 1.2, count: \"1 - 100*y^2*(y^2-1)^2\"}\n";
  driver::PipelineOptions opt;
  opt.surface.size = 0.25;
  opt.attributes =
      std::make_shared<const attrib::AttributeSet>(attrib::parseAttributes(yaml, "case.yaml", m));
  ASSERT_TRUE(opt.strictLayers);  // the default
  try {
    driver::runPipeline(m, opt);
    ADD_FAILURE() << "the layer stage did not fail";
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::Meshing);
    EXPECT_NE(std::string(e.what()).find("face " + std::to_string(*side.begin())), std::string::npos)
        << e.what();
  }
  opt.strictLayers = false;
  const driver::PipelineResult r = driver::runPipeline(m, opt);  // valid, without layers
  ASSERT_TRUE(r.layerFailure.has_value());
  EXPECT_NE(r.layerFailure->find("face " + std::to_string(*side.begin())), std::string::npos);
  EXPECT_FALSE(r.layerReport.has_value());
  EXPECT_TRUE(r.layerOfTet.empty() ||
              std::all_of(r.layerOfTet.begin(), r.layerOfTet.end(), [](int l) { return l < 0; }));
  EXPECT_GT(r.mesh.count(mesh::Topo::Tet), 0);
}

// A wing stub with a sharp trailing edge on a symmetry plane: the root's curves, the two
// of the trailing edge's root vertex and the blend fanned between them, all lie on the
// plane, which is retriangulated around the root.
TEST(LayerJunction, WingStubOnASymmetryPlaneKeepsItsLayersAtTheRoot) {
  const double h = 1.0;
  const model::Model m = model::makeWingStubOnWall(1.0, 0.6, h);
  const std::set<int> wing = facesWhere(m, [&](const Vec3& c) {
    return std::abs(c.x()) < 0.9 * h && std::abs(c.z()) < 0.9 * h && c.y() > -h + 1e-9 && c.y() < 0.9 * h;
  });
  ASSERT_GE(wing.size(), 2u);  // the wing's surface and its tip
  for (bool canonical : {false, true}) {  // Gmsh's mesh at the model's scale, and at 32 times
    SCOPED_TRACE(canonical ? "scale invariant" : "at the model's own scale");
    const JunctionRun run = meshWithLayers(m, wing, 0.05, canonical);
    const layers::LayerReport& report = *run.result.layerReport;
    EXPECT_EQ(report.counts.endedCurves, 0);
    EXPECT_EQ(report.counts.retriangulatedFaces, 1);
    EXPECT_TRUE(report.peeledFaces.empty());
    EXPECT_GT(report.counts.edgeBlends, 0);  // around the trailing edge
    // The root's perimeter (about 2 chords) at size 0.05: some 40 wall vertices.
    EXPECT_GE(expectBoundaryCurvesOnTheirFaces(m, run.layers), 36);
    int blendsOnThePlane = 0;
    for (size_t c = 0; c < run.layers.curves.size(); ++c)
      blendsOnThePlane += run.layers.isBlendCurve[c] && run.layers.curves[c].layerCount() > 0 &&
                          run.layers.curves[c].classification[1].dim == 2;
    EXPECT_GT(blendsOnThePlane, 0);
    // Over all wall vertices as on the other cases: the edge blends around the flat tip keep
    // their cells valid, the tip's fans being ordered by vertex (LayerCells.cpp), on either
    // surface mesh (with the fans ordered by curve index, 93.8% on the second).
    expectFirstHeights(run.result, m, wing, 0.95, 0.98);
  }
}

// A wall continued by a face without layers at a wide angle: a floor creased by 10 degrees
// into the box (an inside angle of 170), out of it (190), or split in its plane (180).
// 5.6 (e) rejects a curve on the face (its cells would be flat), and the curves on the
// crease stay interior with every layer (JunctionCheck::WideAngle): the layers' side
// stands on the other half of the floor. Ending them there would thin the first cell.
class WideJunction : public ::testing::TestWithParam<double> {};

TEST_P(WideJunction, AWallContinuedAtAWideAngleKeepsEveryLayerOnInteriorCurves) {
  const double h = 1.0, crease = GetParam();
  const model::Model m = crease != 0 ? model::makeCreasedBox(crease, h)
                                     : model::makeSplitWallSlab(Vec3(-h, -h, -h), Vec3(h, h, h), {}, {0.0});
  const std::set<int> floor = facesWhere(m, [&](const Vec3& c) { return c.z() < -h + 1e-6 && c.x() < 0; });
  ASSERT_EQ(floor.size(), 1u);
  // The crease: the model edge of both halves of the floor.
  int creaseEdge = -1;
  for (int e = 0; e < m.count(1); ++e) {
    const auto up = m.upward(EntityId{1, e});
    if (up.size() == 2 && std::count(up.begin(), up.end(), *floor.begin()) == 1) {
      const Vec3 c = m.centroid(EntityId{2, up[0] == *floor.begin() ? up[1] : up[0]});
      if (c.x() > 0 && std::abs(c.z() + h) < 0.2 * h) creaseEdge = e;  // the floor's other half
    }
  }
  ASSERT_GE(creaseEdge, 0);
  const JunctionRun run = meshWithLayers(m, floor, 0.2);
  int onCrease = 0;
  for (mesh::Entity v : run.result.mesh.entities(0))
    onCrease += run.result.mesh.classification(v) == EntityId{1, creaseEdge};
  ASSERT_GT(onCrease, 3);
  int wide = 0;
  for (size_t c = 0; c < run.layers.curves.size(); ++c) {
    const layers::GrowthCurve& curve = run.layers.curves[c];
    if (run.layers.junction[c] < 0 || curve.classification[0] != EntityId{1, creaseEdge}) continue;
    EXPECT_EQ(run.layers.junction[c], int(layers::JunctionCheck::WideAngle))
        << layers::nameOf(layers::JunctionCheck(run.layers.junction[c]));
    EXPECT_EQ(curve.layerCount(), 5) << "at " << curve.nodes[0].transpose();
    EXPECT_EQ(curve.classification.back().dim, 3);  // interior: inside the region
    ++wide;
  }
  EXPECT_EQ(wide, onCrease);  // one curve per crease vertex, each kept interior
  EXPECT_EQ(junctionCount(*run.result.layerReport, layers::JunctionCheck::WideAngle), onCrease);
  expectFirstHeights(run.result, m, floor, 0.95, 0.95);
  double worst = 0;
  for (mesh::Entity t : run.result.mesh.entities(3)) {
    const auto v = run.result.mesh.vertices(t);
    double angles[6];
    mesh::tetDihedralAngles(run.result.mesh.point(v[0]), run.result.mesh.point(v[1]),
                            run.result.mesh.point(v[2]), run.result.mesh.point(v[3]), angles);
    worst = std::max(worst, *std::max_element(angles, angles + 6));
  }
  EXPECT_LT(worst, 175.0);
}

INSTANTIATE_TEST_SUITE_P(Creases, WideJunction, ::testing::Values(10.0, 0.0, -10.0),
                         [](const ::testing::TestParamInfo<double>& i) {
                           return i.param > 0 ? std::string("Inside170") : i.param < 0 ? std::string("Outside190")
                                                                                   : std::string("InItsPlane180");
                         });

// The retriangulated surface's self-intersection check (RetriangulatedSurface.h): a plan's
// new triangle through another face's kept triangle is a crossing; the same triangle beside
// it is not; a kept triangle the plan removes does not count.
TEST(RetriangulatedSurface, ANewTriangleThroughAnotherFacesTriangleIsACrossing) {
  mesh::Mesh m;
  const EntityId floor{2, 0}, wall{2, 1};
  const mesh::Entity a = m.createVertex(Vec3(0, 0, 0), floor), b = m.createVertex(Vec3(1, 0, 0), floor),
               c = m.createVertex(Vec3(1, 1, 0), floor), d = m.createVertex(Vec3(0, 1, 0), floor);
  // A triangle of another face standing across the plane z = 0 at y = 0.3, x in (0.35, 0.65).
  const mesh::Entity p = m.createVertex(Vec3(0.2, 0.3, -0.5), wall), q = m.createVertex(Vec3(0.8, 0.3, -0.5), wall),
               r = m.createVertex(Vec3(0.5, 0.3, 0.5), wall);
  const mesh::Entity upright[3] = {p, q, r};
  const mesh::Entity standing = m.buildEntity(mesh::Topo::Triangle, wall, upright);
  auto key = [](mesh::Entity v) { return layers::NodeKey{-1, v.index}; };
  auto planOf = [&](std::array<layers::NodeKey, 3> tri) {
    layers::RetriangulationPlans plans;
    layers::FacePlan plan;
    plan.face = floor.tag;
    plan.fill.push_back(tri);
    plans.plans.push_back(plan);
    return plans;
  };
  const std::vector<layers::GrowthCurve> noCurves;
  const auto through = layers::findSurfaceCrossings(m, noCurves, planOf({key(a), key(b), key(c)}));
  ASSERT_EQ(through.size(), 1u);
  EXPECT_EQ(through[0].face, floor.tag);
  EXPECT_EQ(through[0].otherFace, wall.tag);
  EXPECT_NEAR(through[0].near.z(), 0.0, 1e-12);
  EXPECT_TRUE(layers::findSurfaceCrossings(m, noCurves, planOf({key(a), key(c), key(d)})).empty());
  layers::RetriangulationPlans removing = planOf({key(a), key(b), key(c)});
  removing.plans[0].removedTriangles.push_back(standing);
  EXPECT_TRUE(layers::findSurfaceCrossings(m, noCurves, removing).empty());
}
