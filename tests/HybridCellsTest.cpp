// Hybrid layers (layers/HybridCells.h, `galm mesh --elements hybrid`): the validity rules of
// a prism and a pyramid, and the merge on models built in code. Each merged mesh must be
// valid and conforming (every quad between two cells with quad faces there or on a model
// face), hold the volume of its tet mesh, and read back through Gmsh with the same counts.

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <memory>
#include <set>
#include <string>

#include "MixedMeshes.h"
#include "attrib/AttributeSet.h"
#include "common/Predicates.h"
#include "driver/Pipeline.h"
#include "layers/HybridCells.h"
#include "layers/StarKernel.h"
#include "mesh/Verify.h"
#include "model/Construct.h"
#include "surface/MshFile.h"
#include "ScratchDir.h"

namespace galm {
namespace {

using mesh::Entity;
using mesh::Topo;

// A right prism over the counter-clockwise triangle (0,0,0) (1,0,0) (0,1,0), height h.
std::array<Vec3, 6> rightPrism(double h) {
  return {Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0, 1, 0), Vec3(0, 0, h), Vec3(1, 0, h), Vec3(0, 1, h)};
}

TEST(HybridCells, ARightPrismHasAllSixDecompositionsPositive) {
  EXPECT_TRUE(layers::prismDecompositionsPositive(rightPrism(1.0)));
  EXPECT_TRUE(layers::prismDecompositionsPositive(rightPrism(1e-5)));  // a first layer, aspect 1e5
  std::array<Vec3, 6> flipped = rightPrism(1.0);
  std::swap(flipped[1], flipped[2]);  // the bottom clockwise: every tet inverted
  std::swap(flipped[4], flipped[5]);
  EXPECT_FALSE(layers::prismDecompositionsPositive(flipped));
}

TEST(HybridCells, ATwistedPrismFailsADecompositionThatItsTemplateMayPass) {
  // The top turned by 50 degrees about the prism's axis through vertex 0's corner: the quads
  // fold, so that some of the six splits have a negative tet.
  std::array<Vec3, 6> p = rightPrism(0.3);
  const double a = 50.0 * M_PI / 180.0;
  const Vec3 c(1.0 / 3, 1.0 / 3, 0);
  for (int k = 3; k < 6; ++k) {
    const Vec3 d = p[size_t(k)] - c;
    p[size_t(k)] = c + Vec3(std::cos(a) * d.x() - std::sin(a) * d.y(), std::sin(a) * d.x() + std::cos(a) * d.y(), d.z());
  }
  EXPECT_FALSE(layers::prismDecompositionsPositive(p));
  int positiveSplits = 0;  // but at least one split of it is positive
  std::array<int, 3> ids{0, 1, 2};
  do {
    bool ok = true;
    for (const auto& t : layers::splitPrism(ids))
      ok = ok && orient3d(p[size_t(t[0])], p[size_t(t[1])], p[size_t(t[2])], p[size_t(t[3])]) > 0;
    positiveSplits += ok;
  } while (std::next_permutation(ids.begin(), ids.end()));
  EXPECT_GT(positiveSplits, 0);
}

TEST(HybridCells, APyramidNeedsBothDiagonalSplitsPositive) {
  std::array<Vec3, 5> y{Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(1, 1, 0), Vec3(0, 1, 0), Vec3(0.5, 0.5, 0.7)};
  EXPECT_TRUE(layers::pyramidDecompositionsPositive(y));
  y[4] = Vec3(0.5, 0.5, -0.7);  // apex below the base
  EXPECT_FALSE(layers::pyramidDecompositionsPositive(y));
  // A base folded along 0-2: the split by 0-2 stays positive, the one by 1-3 does not.
  y = {Vec3(0, 0, 0), Vec3(1, 0, 0.6), Vec3(1, 1, 0), Vec3(0, 1, 0.6), Vec3(0.5, 0.5, 0.4)};
  EXPECT_FALSE(layers::pyramidDecompositionsPositive(y));
}

double cellVolume(const mesh::Mesh& m, Entity e) {
  const mesh::EntityList v = m.vertices(e);
  auto tet = [&](int a, int b, int c, int d) {
    return tetVolume(m.point(v[a]), m.point(v[b]), m.point(v[c]), m.point(v[d]));
  };
  if (e.topo == Topo::Tet) return tet(0, 1, 2, 3);
  if (e.topo == Topo::Pyramid) return tet(0, 1, 2, 4) + tet(0, 2, 3, 4);
  return tet(0, 1, 2, 5) + tet(0, 1, 5, 4) + tet(0, 4, 5, 3);  // Prism: template A
}

double meshVolume(const mesh::Mesh& m) {
  double v = 0;
  for (Entity e : m.entities(3)) v += cellVolume(m, e);
  return v;
}

TEST(StarKernel, TheDeepestPointOfACubeIsItsCentreAndDisjointHalfSpacesHaveNone) {
  std::vector<layers::HalfSpace> cube;
  for (int i = 0; i < 3; ++i) {
    Vec3 n = Vec3::Zero();
    n[i] = 1;
    cube.push_back({n, Vec3::Zero()});
    cube.push_back({-n, Vec3::Ones()});
  }
  const std::optional<Vec3> c = layers::kernelCentre(cube, Vec3(0.9, 0.1, 0.2), 2.0);
  ASSERT_TRUE(c.has_value());
  EXPECT_NEAR((*c - Vec3(0.5, 0.5, 0.5)).norm(), 0, 1e-12);
  // x > 1 and x < 0: empty.
  const std::vector<layers::HalfSpace> none{{Vec3(1, 0, 0), Vec3(1, 0, 0)}, {Vec3(-1, 0, 0), Vec3::Zero()}};
  EXPECT_FALSE(layers::kernelCentre(none, Vec3::Zero(), 2.0).has_value());
}

// Prism 0 1 2 / 3 4 5 (a right prism, height 0.2) as its three tets, with three tets on the
// far side of its quad at y = 0 fanned around that quad's diagonal 0-4: the two on the quad's
// triangles have different apexes (q, p), so no pyramid of two of them covers the quad.
// Every other boundary triangle lies on model face 0.
mesh::Mesh prismFacingAFan() {
  mesh::Mesh m;
  const EntityId region{3, 0};
  std::vector<Entity> v;
  for (const Vec3& x : rightPrism(0.2)) v.push_back(m.createVertex(x, region));
  const Entity q = m.createVertex(Vec3(0.75, -0.4, 0.1), region), p = m.createVertex(Vec3(0.25, -0.4, 0.1), region);
  auto tet = [&](std::array<Entity, 4> t) {
    std::array<Vec3, 4> x;
    for (int k = 0; k < 4; ++k) x[size_t(k)] = m.point(t[size_t(k)]);
    if (!(orient3d(x[0], x[1], x[2], x[3]) > 0)) std::swap(t[2], t[3]);
    m.buildEntity(Topo::Tet, region, t);
  };
  for (const auto& t : layers::splitPrism(std::array<int, 3>{0, 1, 2}))
    tet({v[size_t(t[0])], v[size_t(t[1])], v[size_t(t[2])], v[size_t(t[3])]});
  EXPECT_TRUE(m.findEdge(v[0], v[4]).valid()) << "the vertex-ID split takes the quad's diagonal from vertex 0";
  tet({v[0], v[4], v[1], q});
  tet({v[0], v[4], q, p});
  tet({v[0], v[4], p, v[3]});
  for (Entity f : m.entities(2))
    if (m.up(f).size() == 1) m.reclassify(f, EntityId{2, 0});
  for (Entity e : m.entities(1)) {
    bool onFace = false;
    for (Entity f : m.up(e)) onFace = onFace || m.classification(f).dim == 2;
    if (onFace) m.reclassify(e, EntityId{2, 0});
  }
  for (Entity w : m.entities(0)) m.reclassify(w, EntityId{2, 0});
  return m;
}

TEST(HybridCells, AQuadFacingTetsWithDifferentApexesGetsAPyramidWithANewApex) {
  mesh::Mesh m = prismFacingAFan();
  const double volume = [&] {
    double v = 0;
    for (Entity e : m.entities(3)) {
      const mesh::EntityList w = m.vertices(e);
      v += tetVolume(m.point(w[0]), m.point(w[1]), m.point(w[2]), m.point(w[3]));
    }
    return v;
  }();
  std::vector<Entity> corners;
  for (Entity w : m.entities(0)) corners.push_back(w);
  layers::LayerPrism prism;
  for (int k = 0; k < 6; ++k) prism[size_t(k)] = corners[size_t(k)];
  std::vector<int> layerOfPrism, layerOfTet(size_t(m.capacity(Topo::Tet)), -1);
  const layers::HybridStats h = layers::hybridize(m, {{prism, 0}}, layerOfPrism, layerOfTet);
  EXPECT_EQ(h.prisms, 1);
  EXPECT_EQ(h.shellPyramids, 1);
  EXPECT_EQ(m.count(Topo::Prism), 1);
  EXPECT_EQ(m.count(Topo::Pyramid), 1);
  EXPECT_EQ(m.count(Topo::Tet), 6);  // each of the fan's three tets, with either end of the diagonal moved to the apex
  EXPECT_EQ(m.count(Topo::Vertex), 9);
  EXPECT_FALSE(m.findEdge(corners[0], corners[4]).valid()) << "the diagonal is gone with the quad";
  for (Entity e : m.entities(3)) {
    const mesh::EntityList w = m.vertices(e);
    if (e.topo == Topo::Tet) EXPECT_GT(orient3d(m.point(w[0]), m.point(w[1]), m.point(w[2]), m.point(w[3])), 0);
    if (e.topo == Topo::Pyramid)
      EXPECT_TRUE(layers::pyramidDecompositionsPositive(
          {m.point(w[0]), m.point(w[1]), m.point(w[2]), m.point(w[3]), m.point(w[4])}));
  }
  EXPECT_NEAR(meshVolume(m), volume, 1e-12 * volume);
  EXPECT_TRUE(mesh::verify(m).ok()) << mesh::verify(m).summary();
  EXPECT_EQ(testing::facesUsedTheSameWay(m), 0);
}

std::map<Topo, int> cellCounts(const mesh::Mesh& m) {
  return {{Topo::Tet, m.count(Topo::Tet)}, {Topo::Prism, m.count(Topo::Prism)},
          {Topo::Pyramid, m.count(Topo::Pyramid)}, {Topo::Quad, m.count(Topo::Quad)}};
}

// Meshes `m` with `yaml` as tets and as hybrid, and checks the hybrid mesh against the tets.
driver::PipelineResult expectHybrid(const model::Model& m, const std::string& yaml, double size) {
  driver::PipelineOptions opt;
  opt.surface.size = size;
  opt.attributes = std::make_shared<const attrib::AttributeSet>(attrib::parseAttributes(yaml, "case.yaml", m));
  const driver::PipelineResult tets = driver::runPipeline(m, opt);
  opt.hybrid = true;
  driver::PipelineResult r = driver::runPipeline(m, opt);
  EXPECT_TRUE(r.hybrid.has_value());
  if (!r.hybrid) return r;
  const layers::HybridStats& h = *r.hybrid;
  EXPECT_EQ(int(r.layerPrisms.size()), h.prisms + h.splitPrisms);
  EXPECT_EQ(r.mesh.count(Topo::Prism), h.prisms);
  EXPECT_EQ(r.mesh.count(Topo::Pyramid), h.pyramids);
  EXPECT_TRUE(mesh::verify(r.mesh).ok()) << mesh::verify(r.mesh).summary();
  const std::vector<std::string> problems = driver::checkAgainstModel(r.mesh, m);
  EXPECT_TRUE(problems.empty()) << problems.front();
  // Every prism and pyramid: all its decompositions positive.
  for (Entity e : r.mesh.entities(3)) {
    const mesh::EntityList v = r.mesh.vertices(e);
    if (e.topo == Topo::Prism) {
      std::array<Vec3, 6> x;
      for (int k = 0; k < 6; ++k) x[size_t(k)] = r.mesh.point(v[k]);
      EXPECT_TRUE(layers::prismDecompositionsPositive(x));
    } else if (e.topo == Topo::Pyramid) {
      std::array<Vec3, 5> x;
      for (int k = 0; k < 5; ++k) x[size_t(k)] = r.mesh.point(v[k]);
      EXPECT_TRUE(layers::pyramidDecompositionsPositive(x));
    }
  }
  // Conforming: a quad inside a region between two cells, a quad on a model face on the
  // cells of the face's region uses, and never a quad with a tet on it.
  for (Entity q : r.mesh.entities(2)) {
    if (q.topo != Topo::Quad) continue;
    const EntityId on = r.mesh.classification(q);
    const auto up = r.mesh.up(q);
    for (Entity c : up) EXPECT_NE(c.topo, Topo::Tet);
    if (on.dim == 3) EXPECT_EQ(up.size(), 2u);
    else {
      int uses = 0;
      for (int side : {-1, +1}) uses += m.regionOf(FaceUse{on.tag, side}).has_value();
      EXPECT_EQ(int(up.size()), uses);
    }
  }
  EXPECT_EQ(galm::testing::facesUsedTheSameWay(r.mesh), 0);  // no overlapping cells
  // The same volume as the tet mesh of the same options.
  const double vt = meshVolume(tets.mesh), vh = meshVolume(r.mesh);
  EXPECT_NEAR(vh, vt, 1e-9 * vt);
  // Gmsh reads the MSH file back with the same counts.
  const std::string path = galm::testing::scratch().file("hybrid_test.msh");
  surface::writeMsh(r.mesh, surface::PhysicalNames{}, path, r.layerOfTet, {}, r.layerOfPrism);
  const surface::MshContents back = surface::readMsh(path);
  std::filesystem::remove(path);
  EXPECT_EQ(cellCounts(back.mesh), cellCounts(r.mesh));
  int layered = 0;  // every prism read back with its layer
  for (Entity e : back.mesh.entities(3))
    if (e.topo == Topo::Prism) layered += size_t(e.index) < back.layerOfPrism.size() && back.layerOfPrism[size_t(e.index)] >= 0;
  EXPECT_EQ(layered, h.prisms);
  return r;
}

// A cube in a box, layers on the cube: edge and vertex blends at its convex edges and
// corners. Their cells above the base are prisms too.
TEST(HybridCells, ACubesLayersWithBlendsBecomePrisms) {
  const model::Model m = model::makeCubeInBox(1.0, 3.0);
  const driver::PipelineResult r = expectHybrid(
      m, "faces:\n  - select: {inside: [-1.01, -1.01, -1.01, 1.01, 1.01, 1.01]}\n"
         "    layers: {first: 0.01, ratio: 1.3, count: 5}\n",
      0.3);
  ASSERT_TRUE(r.hybrid);
  EXPECT_GT(r.layerReport->counts.blendTriangles, 0);
  EXPECT_GE(r.hybrid->prisms, 0.95 * double(r.layerPrisms.size()));
}

// A box on a floor without layers: the layers run onto the floor (7.6), so the side quads
// of the prisms there lie on the floor: boundary quads.
TEST(HybridCells, LayersRunningOntoAFaceWithoutLayersEndInBoundaryQuads) {
  const double h = 3.0;
  const model::Model m = model::makeBoxOnFloor(1.0, 0.8, h);
  const driver::PipelineResult r = expectHybrid(
      m, "faces:\n  - select: {inside: [-1.01, -1.01, -3.01, 1.01, 1.01, -2.19]}\n"
         "    layers: {first: 0.01, ratio: 1.3, count: 4}\n",
      0.3);
  ASSERT_TRUE(r.hybrid);
  EXPECT_GT(r.hybrid->boundaryQuads, 0);
  EXPECT_GE(r.hybrid->prisms, 0.95 * double(r.layerPrisms.size()));
  int onFaces = 0;
  for (Entity q : r.mesh.entities(2))
    if (q.topo == Topo::Quad && r.mesh.classification(q).dim == 2) ++onFaces;
  EXPECT_EQ(onFaces, r.hybrid->boundaryQuads);
}

}  // namespace
}  // namespace galm
