// Thin sections in the whole pipeline: `galm mesh` with an attribute file's `thickness:`
// request on models built in code, and the external thin-walled parts.

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <functional>

#include "attrib/AttributeSet.h"
#include "common/Thresholds.h"
#include "common/Predicates.h"
#include "driver/Pipeline.h"
#include "mesh/Quality.h"
#include "mesh/Verify.h"
#include "model/Construct.h"
#include "thin/PathSplits.h"
#include "thin/QualitySwaps.h"
#include "thin/Thicken.h"
#include "thin/ThinTopology.h"

namespace galm {
namespace {

// The smallest number of tets an isotropic mesh with `through` elements across a wall of
// thickness t can have: its edges are at most t / through long, and a tet with edges of
// length h holds at most the volume of the regular one, h^3 / (6 sqrt 2). Every real
// isotropic mesh has more, so a ratio against this bound understates galm's gain.
double isotropicLowerBound(double volume, double t, int through) {
  double h = t / through;
  return volume / (h * h * h / (6.0 * std::sqrt(2.0)));
}

// The volume of the tets of m.
double meshVolume(const mesh::Mesh& m) {
  double vol = 0;
  for (mesh::Entity e : m.entities(3)) {
    auto v = m.vertices(e);
    vol += tetVolume(m.point(v[0]), m.point(v[1]), m.point(v[2]), m.point(v[3]));
  }
  return vol;
}

// A rebuilt thin body is stacks of wedges on its reference wall's triangles, each split into
// three tets: their dihedral angles are the base triangle's angles (at the edges through the
// thickness), 90 degrees (base or top against a side) and 90 degrees plus the tilt of the
// side diagonals (atan of the layer height over the triangle's size). So a rebuilt body's
// largest dihedral is its wall triangles' largest angle, which Gmsh's Frontal-Delaunay keeps
// near 120 degrees on a plain face (kWedgeBoundDeg adds the tilt and a margin), and where
// imprinted edges split the wall's triangles the split adds up to one more such margin.
constexpr double kWedgeBoundDeg = 150.0;
constexpr double kImprintedWedgeBoundDeg = 160.0;

TEST(ThinPipeline, PlateMeshedWithAThicknessRequestGetsFourThrough) {
  const double t = 0.5;
  model::Model m = model::makeBox(Vec3(0, 0, 0), Vec3(10, 8, t));
  driver::PipelineOptions opt;
  opt.surface.size = 1.0;
  opt.attributes = std::make_shared<attrib::AttributeSet>(attrib::parseAttributes(
      "thickness:\n  - select: all\n    elements: 4\n", "plate.yaml", m));
  driver::PipelineResult r = driver::runPipeline(m, opt);
  ASSERT_EQ(r.thickness.size(), 1u);
  const thin::ThickenReport& rep = r.thickness[0];
  EXPECT_GT(rep.before.deficient, 0);
  EXPECT_EQ(rep.after.deficient, 0);
  EXPECT_EQ(rep.after.minThrough, 4);
  ASSERT_EQ(rep.bodies.size(), 1u);
  EXPECT_TRUE(rep.bodies[0].remeshed) << rep.bodies[0].reason;
  EXPECT_EQ(rep.bodies[0].reference.size(), 1u);
  EXPECT_EQ(rep.bodies[0].opposite.size(), 1u);
  EXPECT_EQ(rep.bodies[0].sides.size(), 4u);
  EXPECT_TRUE(driver::checkAgainstModel(r.mesh, m).empty());
  EXPECT_TRUE(mesh::verify(r.mesh).ok());
  EXPECT_EQ(rep.after.tets, r.mesh.count(mesh::Topo::Tet));
  EXPECT_EQ(rep.after.tets % 12, 0);  // 3 tets per wedge, 4 wedges per column
  EXPECT_LT(rep.after.maxDihedral, kWedgeBoundDeg);
  // The volume is the plate's, and the mesh is far smaller than an isotropic one.
  EXPECT_NEAR(meshVolume(r.mesh), 10 * 8 * t, 1e-9);
  EXPECT_LT(rep.after.tets, isotropicLowerBound(10 * 8 * t, t, 4) / 5);
}

// The mesh edges on model edges whose ends (a, b) pass `on`: how many, and their length.
std::pair<int, double> chainWhere(const mesh::Mesh& m,
                                  const std::function<bool(const Vec3&, const Vec3&)>& on) {
  int count = 0;
  double length = 0;
  for (mesh::Entity e : m.entities(1)) {
    if (m.classification(e).dim != 1) continue;
    const Vec3 a = m.point(m.down(e, 0)), b = m.point(m.down(e, 1));
    if (on(a, b)) {
      ++count;
      length += (b - a).norm();
    }
  }
  return {count, length};
}

// Meshes m isotropically at `size` (into r) and thickens it to `through` elements.
thin::ThickenReport meshAndThicken(const model::Model& m, double size, int through,
                                   driver::PipelineResult& r) {
  driver::PipelineOptions opt;
  opt.surface.size = size;
  r = driver::runPipeline(m, opt);
  thin::ThickenOptions o;
  o.through = through;
  return thin::thicken(r.mesh, m, o);
}

// The walls are split into CAD faces differently (top: two faces, bottom: three, along
// other lines), as CAD systems do with formed parts: the opposite wall's edge is imprinted
// on the reference wall before the body is rebuilt, and every model edge stays meshed.
TEST(ThinPipeline, WallsSplitDifferentlyAreImprinted) {
  const double t = 0.5;
  model::Model m = model::makeSplitWallSlab(Vec3(0, 0, 0), Vec3(6, 5, t), {2.7}, {1.3, 4.1});
  ASSERT_EQ(m.count(2), 9);
  driver::PipelineResult r;
  thin::ThickenReport rep = meshAndThicken(m, 0.8, 4, r);
  ASSERT_EQ(rep.bodies.size(), 1u);
  const thin::BodyRemesh& body = rep.bodies[0];
  ASSERT_TRUE(body.remeshed) << body.reason;
  EXPECT_EQ(body.reference.size(), 3u);  // the wall with more faces
  EXPECT_EQ(body.opposite.size(), 2u);
  EXPECT_GT(body.imprintSplits, 0);
  EXPECT_EQ(rep.after.deficient, 0);
  EXPECT_EQ(rep.after.minThrough, 4);
  EXPECT_LT(rep.after.maxDihedral, kImprintedWedgeBoundDeg);
  EXPECT_TRUE(mesh::verify(r.mesh).ok());
  auto problems = driver::checkAgainstModel(r.mesh, m);
  EXPECT_TRUE(problems.empty()) << problems[0];
  // The opposite wall's split line is a chain of mesh edges from one side to the other.
  auto [onCut, length] = chainWhere(r.mesh, [&](const Vec3& a, const Vec3& b) {
    return std::abs(a.x() - 2.7) < 1e-9 && std::abs(b.x() - 2.7) < 1e-9 && std::abs(a.z() - t) < 1e-9;
  });
  EXPECT_GT(onCut, 3);
  EXPECT_NEAR(length, 5.0, 1e-9);
}

// 12.2.3, the unswappable diagonal: a side face of the slab is split by a model edge that
// runs slanted across the thickness, so a lateral quad has that edge as its diagonal and
// no swap may remove it (A.4 refuses edges on model edges). The thesis splits such a
// diagonal as many times as the quad's sides and makes zigzags of the two triangles; the
// rebuild does that by making the model edge a path of N edges between the corner on one
// wall and the corner on the other.
TEST(ThinPipeline, UnswappableDiagonalBecomesAPathOfNEdges) {
  const double t = 0.5;
  model::Model m = model::makeSplitWallSlab(Vec3(0, 0, 0), Vec3(6, 5, t), {}, {}, {{2.0, 2.3}});
  ASSERT_EQ(m.count(2), 7);
  driver::PipelineResult r;
  thin::ThickenReport rep = meshAndThicken(m, 0.8, 4, r);
  ASSERT_EQ(rep.bodies.size(), 1u);
  const thin::BodyRemesh& body = rep.bodies[0];
  ASSERT_TRUE(body.remeshed) << body.reason;
  EXPECT_EQ(body.sides.size(), 5u);
  EXPECT_GT(rep.before.deficient, 0);
  EXPECT_EQ(rep.after.deficient, 0);
  EXPECT_EQ(rep.after.minThrough, 4);
  EXPECT_TRUE(mesh::verify(r.mesh).ok());
  auto problems = driver::checkAgainstModel(r.mesh, m);
  EXPECT_TRUE(problems.empty()) << problems[0];
  // The slanted model edge: 4 mesh edges from (2, 0, 0) to (2.3, 0, t).
  auto onSlant = [&](const Vec3& x) {
    return std::abs(x.y()) < 1e-9 && std::abs(x.x() - (2.0 + 0.3 * x.z() / t)) < 1e-9;
  };
  auto [onDiagonal, length] = chainWhere(r.mesh, [&](const Vec3& a, const Vec3& b) {
    return onSlant(a) && onSlant(b) && std::abs(a.z() - b.z()) > 1e-9;
  });
  EXPECT_EQ(onDiagonal, 4);
  EXPECT_NEAR(length, std::hypot(0.3, t), 1e-9);
  EXPECT_LT(rep.after.maxDihedral, kImprintedWedgeBoundDeg);
}

// A refined mesh of a model of two regions: every path refined, valid, conforming to m.
void expectRefinedAndConforming(const thin::ThickenReport& rep, const driver::PipelineResult& r,
                                const model::Model& m) {
  EXPECT_GT(rep.before.deficient, 0);
  EXPECT_EQ(rep.after.deficient, 0);
  EXPECT_EQ(rep.after.minThrough, 4);
  EXPECT_TRUE(mesh::verify(r.mesh).ok()) << mesh::verify(r.mesh).summary();
  auto problems = driver::checkAgainstModel(r.mesh, m);
  EXPECT_TRUE(problems.empty()) << problems[0];
}

// The volume and the tet count of each of the two regions of m.
std::pair<std::array<double, 2>, std::array<int, 2>> regionVolumes(const mesh::Mesh& m) {
  std::array<double, 2> volume{0, 0};
  std::array<int, 2> tets{0, 0};
  for (mesh::Entity e : m.entities(3)) {
    auto v = m.vertices(e);
    const int g = m.classification(e).tag;
    volume[g] += tetVolume(m.point(v[0]), m.point(v[1]), m.point(v[2]), m.point(v[3]));
    ++tets[g];
  }
  return {volume, tets};
}

// A thin plate on a thick block (two solids sharing the face between them): the plate is
// searched from its side of the shared face and rebuilt with that face as its reference
// wall, whose triangles the block's tets keep standing on; the block is left as it was.
TEST(ThinPipeline, PlateOnABlockIsRebuiltOnTheSharedFace) {
  const double t = 0.5, zSplit = 5.0;  // the block: 5 mm, 10 edges at size 0.5
  model::Model m = model::makeStackedBoxes(Vec3(0, 0, 0), Vec3(6, 5, zSplit + t), zSplit);
  ASSERT_EQ(m.count(3), 2);
  ASSERT_EQ(m.count(2), 11);
  driver::PipelineResult r;
  thin::ThickenReport rep = meshAndThicken(m, 0.5, 4, r);
  // Which region is the plate: the one above the split.
  int plate = -1;
  for (int g = 0; g < 2; ++g)
    if (m.centroid({3, g}).z() > zSplit) plate = g;
  ASSERT_GE(plate, 0);
  ASSERT_EQ(rep.bodies.size(), 2u);
  for (const thin::BodyRemesh& b : rep.bodies) {
    if (b.region == plate) {
      EXPECT_TRUE(b.remeshed) << b.reason;
      // The reference wall is the shared face z = zSplit.
      ASSERT_EQ(b.reference.size(), 1u);
      EXPECT_NEAR(m.centroid({2, b.reference[0]}).z(), zSplit, 1e-9);
    } else {
      EXPECT_FALSE(b.remeshed);
    }
  }
  expectRefinedAndConforming(rep, r, m);
  // Both solids keep their volumes; the plate is 4 wedges (12 tets) per column.
  auto [volume, tets] = regionVolumes(r.mesh);
  EXPECT_NEAR(volume[plate], 6 * 5 * t, 1e-9);
  EXPECT_NEAR(volume[1 - plate], 6 * 5 * zSplit, 1e-9);
  EXPECT_EQ(tets[plate] % 12, 0);
  EXPECT_LT(rep.after.maxDihedral, kImprintedWedgeBoundDeg);
  // Every wall vertex with an opposite vertex has 4 edges through (the block's 10 already).
  EXPECT_GT(rep.before.deficient, 0);
  EXPECT_EQ(rep.after.deficient, 0);
  EXPECT_GE(rep.after.minThrough, 4);
}

// A thin tube welded onto a thick block (the upper region): the tube is rebuilt, the block
// refilled under its foot; both keep their volumes (the tube's within the relative
// `tubeTolerance` its facets allow) and the mesh conforms to the model.
void expectTubeRebuiltOnItsBlock(const model::Model& m, double size, double tubeVolume,
                                 double tubeTolerance, double blockVolume) {
  ASSERT_EQ(m.count(3), 2);
  driver::PipelineResult r;
  thin::ThickenReport rep = meshAndThicken(m, size, 4, r);
  const int tube = m.centroid({3, 0}).z() > 0 ? 0 : 1;
  ASSERT_EQ(rep.bodies.size(), 2u);
  const thin::BodyRemesh& body = rep.bodies[tube];
  ASSERT_TRUE(body.remeshed) << body.reason;
  EXPECT_GT(body.refilledTets, 0);
  EXPECT_FALSE(rep.bodies[1 - tube].remeshed);
  expectRefinedAndConforming(rep, r, m);
  const std::array<double, 2> volume = regionVolumes(r.mesh).first;
  EXPECT_NEAR(volume[tube], tubeVolume, tubeTolerance * tubeVolume);
  EXPECT_NEAR(volume[1 - tube], blockVolume, 1e-9 * blockVolume);
  EXPECT_LT(rep.after.maxDihedral, kFillMaxDihedralDeg);  // refilled tets: the volume repair's bound
}

// A thin square tube welded onto a thick block: the tube's foot is a side strip shared with
// the block, and the block's top inside the foot ends on the tube's inner edges. The seam
// edges keep their vertices (both walls' discretisations made to match), and the block's
// tets on the re-made foot are filled again, so the mesh stays conforming.
TEST(ThinPipeline, TubeOnABlockIsRebuiltAndTheBlockRefilledUnderItsFoot) {
  const double side = 4, wall = 0.4, height = 3, block = 6, inner = side - 2 * wall;
  expectTubeRebuiltOnItsBlock(model::makeTubeOnBlock(side, wall, height, block), 0.5,
                              (side * side - inner * inner) * height, 1e-9, side * side * block);
}

// The same with a round pipe: the seams are circles, so the splits that match the two
// walls' discretisations put vertices off the straight mesh edges, on the curve.
TEST(ThinPipeline, RoundPipeOnABlockKeepsItsCircularSeams) {
  const double ri = 1.0, ro = 1.2, height = 2, w = 2, block = 4;
  // (The pipe's facets lose about (2 pi / n)^2 / 6 of each circle for n chords: 1% at
  // size 0.3. The block's faces are planes: its volume is exact.)
  expectTubeRebuiltOnItsBlock(model::makePipeOnBlock(ri, ro, height, w, block), 0.3,
                              M_PI * (ro * ro - ri * ri) * height, 0.02, 4 * w * w * block);
}

// Conjugate heat transfer: a fluid block with boundary layers grown from the face it shares
// with a thin solid plate, and a thickness request on every region. The plate is rebuilt on
// that face as its reference wall, so the layers keep standing on its triangles; the fluid
// (with layers) is left as it is, with the reason; every layer tet is still there.
TEST(ThinPipeline, ThinPlateBesideALayeredFluidIsRebuiltAndTheLayersStay) {
  const double t = 0.5, zSplit = 5.0;
  model::Model m = model::makeStackedBoxes(Vec3(0, 0, 0), Vec3(6, 5, zSplit + t), zSplit);
  const int plate = m.centroid({3, 0}).z() > zSplit ? 0 : 1, fluid = 1 - plate;
  const std::string layers = "faces:\n  - select: {inside: [-0.01, -0.01, 4.99, 6.01, 5.01, 5.01]}\n"
                             "    layers: {first: 0.02, ratio: 1.2, count: 4, into: " +
                             std::to_string(fluid) + "}\n";
  auto run = [&](const std::string& yaml) {
    driver::PipelineOptions opt;
    opt.surface.size = 0.5;
    opt.attributes = std::make_shared<attrib::AttributeSet>(attrib::parseAttributes(yaml, "cht.yaml", m));
    return driver::runPipeline(m, opt);
  };
  auto layerTetsOf = [&](const driver::PipelineResult& p) {
    int n = 0;
    for (mesh::Entity e : p.mesh.entities(3))
      if (e.index < int(p.layerOfTet.size()) && p.layerOfTet[e.index] >= 0) {
        ++n;
        EXPECT_EQ(p.mesh.classification(e).tag, fluid);
      }
    return n;
  };
  const int layerTets = layerTetsOf(run(layers));  // the same run without the request
  ASSERT_GT(layerTets, 0);
  driver::PipelineResult r = run(layers + "thickness:\n  - select: all\n    elements: 4\n");
  ASSERT_EQ(r.thickness.size(), 1u);
  const thin::ThickenReport& rep = r.thickness[0];
  ASSERT_EQ(rep.bodies.size(), 2u);
  EXPECT_TRUE(rep.bodies[plate].remeshed) << rep.bodies[plate].reason;
  EXPECT_FALSE(rep.bodies[fluid].remeshed);
  EXPECT_NE(rep.bodies[fluid].reason.find("boundary layers"), std::string::npos) << rep.bodies[fluid].reason;
  EXPECT_GT(rep.before.deficient, 0);
  EXPECT_LT(rep.after.deficient, rep.before.deficient);
  // Every layer tet is still there, with its layer index.
  EXPECT_EQ(layerTetsOf(r), layerTets);
  // No path is left on the plate's faces (but for the shared one, seen from the fluid).
  for (const thin::RemainingPath& p : rep.remaining) {
    const bool plateOnly = m.regionOf({p.face, -1}) != fluid && m.regionOf({p.face, +1}) != fluid;
    EXPECT_FALSE(plateOnly) << "face " << p.face << ": " << p.reason;
  }
  EXPECT_TRUE(mesh::verify(r.mesh).ok()) << mesh::verify(r.mesh).summary();
  auto problems = driver::checkAgainstModel(r.mesh, m);
  EXPECT_TRUE(problems.empty()) << problems[0];
  const std::array<double, 2> volume = regionVolumes(r.mesh).first;
  EXPECT_NEAR(volume[plate], 6 * 5 * t, 1e-9);
  EXPECT_NEAR(volume[fluid], 6 * 5 * zSplit, 1e-9);
}

// A tube whose inner cylinder has its seam 100 degrees from the outer one's: each wall's
// seam is imprinted on the other's image (the crossing is a jump in the face parameter).
TEST(ThinPipeline, WallSeamsInDifferentPlacesAreImprinted) {
  model::Model m = model::makeRing(1.0, 1.2, 1.0, 100.0);
  driver::PipelineResult r;
  thin::ThickenReport rep = meshAndThicken(m, 0.3, 3, r);
  ASSERT_EQ(rep.bodies.size(), 1u);
  ASSERT_TRUE(rep.bodies[0].remeshed) << rep.bodies[0].reason;
  EXPECT_GT(rep.bodies[0].imprintSplits, 0);
  EXPECT_EQ(rep.after.deficient, 0);
  EXPECT_EQ(rep.after.minThrough, 3);
  EXPECT_TRUE(mesh::verify(r.mesh).ok());
  auto problems = driver::checkAgainstModel(r.mesh, m);
  EXPECT_TRUE(problems.empty()) << problems[0];
  // Every seam (a model edge with one face) is a chain of mesh edges as long as the tube.
  for (int e = 0; e < m.count(1); ++e) {
    if (m.upward({1, e}).size() != 1) continue;
    double length = 0;
    for (mesh::Entity x : r.mesh.entities(1))
      if (r.mesh.classification(x) == EntityId{1, e})
        length += (r.mesh.point(r.mesh.down(x, 0)) - r.mesh.point(r.mesh.down(x, 1))).norm();
    EXPECT_NEAR(length, 1.0, 1e-9) << "seam edge " << e;
  }
}

int tetsOver(const mesh::Mesh& m, double deg) {
  int n = 0;
  for (mesh::Entity t : m.entities(3)) {
    auto v = m.vertices(t);
    n += mesh::tetMaxDihedralAngle(m.point(v[0]), m.point(v[1]), m.point(v[2]), m.point(v[3])) > deg;
  }
  return n;
}

// 13.2: swaps around the flattest tets of an isotropic mesh of a plate leave fewer tets over
// the threshold and a valid mesh of the same volume.
TEST(ThinPipeline, QualitySwapsReduceLargeDihedrals) {
  model::Model m = model::makeBox(Vec3(0, 0, 0), Vec3(10, 8, 0.5));
  driver::PipelineOptions opt;
  opt.surface.size = 1.0;
  driver::PipelineResult r = driver::runPipeline(m, opt);
  const int before = tetsOver(r.mesh, 150.0);
  ASSERT_GT(before, 0);
  thin::QualityResult q = thin::swapLargeDihedrals(r.mesh, 150.0);
  EXPECT_EQ(q.candidates, before);
  EXPECT_GT(q.swaps, 0);
  EXPECT_LT(tetsOver(r.mesh, 150.0), before);
  EXPECT_TRUE(mesh::verify(r.mesh).ok());
  EXPECT_TRUE(driver::checkAgainstModel(r.mesh, m).empty());
  EXPECT_NEAR(meshVolume(r.mesh), 10 * 8 * 0.5, 1e-9);
}

TEST(ThinPipeline, ThickBoxIsLeftAlone) {
  model::Model m = model::makeBox(Vec3(0, 0, 0), Vec3(2, 2, 2));
  driver::PipelineOptions opt;
  opt.surface.size = 0.25;
  opt.attributes = std::make_shared<attrib::AttributeSet>(attrib::parseAttributes(
      "thickness:\n  - select: all\n    elements: 4\n", "box.yaml", m));
  driver::PipelineResult r = driver::runPipeline(m, opt);
  ASSERT_EQ(r.thickness.size(), 1u);
  EXPECT_EQ(r.thickness[0].before.deficient, 0);
  EXPECT_EQ(r.thickness[0].after.tets, r.thickness[0].before.tets);
  EXPECT_FALSE(r.thickness[0].bodies[0].remeshed);
}

}  // namespace
}  // namespace galm

namespace galm {
namespace {

// The pipeline on m at `size` with `thickness: {select: all, elements: 4}`.
driver::PipelineResult meshWithFourThrough(const model::Model& m, double size) {
  driver::PipelineOptions opt;
  opt.surface.size = size;
  opt.attributes = std::make_shared<attrib::AttributeSet>(attrib::parseAttributes(
      "thickness:\n  - select: all\n    elements: 4\n", "part.yaml", m));
  return driver::runPipeline(m, opt);
}

// A thick block with a thin web (issue 18): an I-section whose web (0.3 thick) has 3 edges
// through at size 0.1 while the flanges (1 thick) have 10. The region is not thin
// everywhere, so the web is cut out of it along its junctions with the flanges (ThinCut.h:
// two cut faces, one per flange), rebuilt as columns of 4 wedges, and the paths from one
// side's junction edge to the other's, which run through the flanges' tets beside the
// cuts, are split (PathSplits.h). Measured on the original model: every wall vertex with
// an opposite vertex has 4 edges through, the mesh is valid on the one region it has.
TEST(ThinPipeline, AThickBlockWithAThinWebGetsFourThroughTheWeb) {
  const double web = 0.3;
  model::Model m = model::makeFlangedWeb(3, 1, web, 2, 3);
  ASSERT_EQ(m.count(3), 1);
  driver::PipelineResult r = meshWithFourThrough(m, 0.1);
  EXPECT_EQ(r.thinCuts, 2);  // the web's junctions with the two flanges
  ASSERT_EQ(r.thickness.size(), 1u);
  const thin::ThickenReport& rep = r.thickness[0];
  EXPECT_GT(rep.before.deficient, 0);
  EXPECT_EQ(rep.after.deficient, 0);
  EXPECT_GE(rep.after.minThrough, 4);
  for (const thin::RemainingPath& p : rep.remaining)
    ADD_FAILURE() << "left: face " << p.face << " at " << p.point.transpose() << ", " << p.shortest
                  << " edges: " << p.reason;
  bool webRebuilt = false;
  for (const thin::BodyRemesh& b : rep.bodies) webRebuilt = webRebuilt || b.remeshed;
  EXPECT_TRUE(webRebuilt);
  // Valid and conforming on the model itself: one region, the cut faces' triangles interior.
  EXPECT_TRUE(driver::checkAgainstModel(r.mesh, m).empty());
  EXPECT_TRUE(mesh::verify(r.mesh).ok());
  for (mesh::Entity t : r.mesh.entities(3)) EXPECT_EQ(r.mesh.classification(t), (EntityId{3, 0}));
  EXPECT_NEAR(meshVolume(r.mesh), m.measure({3, 0}), 1e-6 * m.measure({3, 0}));
  EXPECT_LT(rep.after.maxDihedral, kFillMaxDihedralDeg);  // refilled tets: the volume repair's bound
  // The flanges keep an isotropic mesh: far fewer tets than an isotropic mesh with 4
  // through the web everywhere.
  EXPECT_LT(rep.after.tets, isotropicLowerBound(m.measure({3, 0}), web, 4) / 5);
}

}  // namespace
}  // namespace galm

namespace galm {
namespace {

// An L-bracket (issue 18): a leg 0.3 thick on a thick base, a fillet in the inner corner,
// the leg's outer face flush with the base's side (one CAD face down to the floor). The
// leg's inner face ends at the fillet; its opposite face runs on into the base, so the cut
// ends on that face along the edge's image there (ThinCut.h), splitting it. The leg is
// rebuilt with 4 through; the base and the fillet keep an isotropic mesh.
TEST(ThinPipeline, AnLBracketWithAFilletOnAThickBaseGetsFourThroughItsLeg) {
  const double leg = 0.3;
  model::Model m = model::makeFilletedLBracket(2.5, 1, leg, 2, 0.3, 2);
  ASSERT_EQ(m.count(3), 1);
  driver::PipelineResult r = meshWithFourThrough(m, 0.1);
  EXPECT_EQ(r.thinCuts, 1);  // the leg's inner face at the fillet, onto the outer face
  ASSERT_EQ(r.thickness.size(), 1u);
  const thin::ThickenReport& rep = r.thickness[0];
  EXPECT_GT(rep.before.deficient, 0);
  EXPECT_EQ(rep.after.deficient, 0) << rep.remaining.size() << " left, the first: "
                                    << (rep.remaining.empty() ? "" : rep.remaining[0].reason);
  EXPECT_GE(rep.after.minThrough, 4);
  EXPECT_TRUE(driver::checkAgainstModel(r.mesh, m).empty());
  EXPECT_TRUE(mesh::verify(r.mesh).ok());
  for (mesh::Entity t : r.mesh.entities(3)) EXPECT_EQ(r.mesh.classification(t), (EntityId{3, 0}));
  EXPECT_NEAR(meshVolume(r.mesh), m.measure({3, 0}), 1e-3 * m.measure({3, 0}));  // chords on the fillet
  EXPECT_LT(rep.after.maxDihedral, kFillMaxDihedralDeg);  // refilled tets: the volume repair's bound
}

// Splits along deficient paths (PathSplits.h) on a coarse isotropic mesh of a plate, two
// elements asked through it. A vertex on the plate's outline has its shortest path along
// a side face: only a split on the face, its new vertex on the CAD face, makes it longer.
// With boundary splits, fewer paths are left than with interior ones only; the mesh stays
// valid and conforming, no split passes the dihedral bound (or the worst tet it replaced),
// every new boundary vertex lies on its face or edge, and the tets' values are carried.
// The largest dihedral angle of tet e.
double largestDihedral(const mesh::Mesh& m, mesh::Entity e) {
  auto v = m.vertices(e);
  return mesh::tetMaxDihedralAngle(m.point(v[0]), m.point(v[1]), m.point(v[2]), m.point(v[3]));
}

TEST(PathSplits, SplitsOnTheModelsFacesWhereThePathRunsAlongThem) {
  const double t = 0.5;
  model::Model m = model::makeBox(Vec3(0, 0, 0), Vec3(6, 4, t));
  driver::PipelineOptions opt;
  opt.surface.size = 1.0;
  const driver::PipelineResult r = driver::runPipeline(m, opt);
  thin::OppositeOptions so;
  so.through = 2;
  const int before = thin::findOppositeVertices(r.mesh, m, so).deficient;
  ASSERT_GT(before, 0);
  double worstBefore = 0;
  for (mesh::Entity e : r.mesh.entities(3)) worstBefore = std::max(worstBefore, largestDihedral(r.mesh, e));

  mesh::Mesh interior = r.mesh;
  thin::PathSplitOptions io;
  io.maxDihedralDeg = kFillMaxDihedralDeg;
  const thin::PathSplitStats inside = thin::splitDeficientPaths(interior, m, so, io);

  mesh::Mesh split = r.mesh;
  thin::PathSplitOptions bo = io;
  bo.onBoundary = true;
  std::vector<int> values(size_t(split.capacity(mesh::Topo::Tet)), 7);
  bo.tetValues = &values;
  const int verticesBefore = split.count(mesh::Topo::Vertex);
  const thin::PathSplitStats both = thin::splitDeficientPaths(split, m, so, bo);
  EXPECT_GT(both.splits, 0);
  EXPECT_LT(both.left, inside.left) << inside.left << " left by interior splits";
  EXPECT_TRUE(mesh::verify(split).ok());
  EXPECT_TRUE(driver::checkAgainstModel(split, m).empty());
  const double tol = 1e-7 * m.boundingBox().diagonal();
  int onBoundary = 0;
  for (mesh::Entity v : split.entities(0)) {
    if (v.index < verticesBefore) continue;
    const EntityId on = split.classification(v);
    if (on.dim == 2) {
      EXPECT_LT(m.closestPointOnFace(on.tag, split.point(v)).distance, tol);
      ++onBoundary;
    } else if (on.dim == 1) {
      EXPECT_LT(m.closestPointOnEdge(on.tag, split.point(v)).distance, tol);
      ++onBoundary;
    }
  }
  EXPECT_GT(onBoundary, 0);
  for (mesh::Entity e : split.entities(3)) {
    EXPECT_LE(largestDihedral(split, e), std::max(kFillMaxDihedralDeg, worstBefore) + 1e-9);
    ASSERT_LT(size_t(e.index), values.size());
    EXPECT_EQ(values[size_t(e.index)], 7);
  }
}

}  // namespace
}  // namespace galm
