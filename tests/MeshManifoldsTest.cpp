// Tests of mesh manifolds (thesis 5.4) and face-use subsets (5.5): exact angles on
// hand-built triangles, exact manifold and subset counts on hand-built corners and on real
// surface meshes of the Construct.h models.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <set>

#include "driver/Pipeline.h"
#include "layers/MeshManifolds.h"
#include "mesh/Verify.h"
#include "model/Construct.h"

namespace galm {
namespace {

using layers::MeshFaceUse;
using layers::MeshManifold;
using mesh::Entity;
using mesh::Topo;
constexpr double kPi = std::numbers::pi;
constexpr double kTol = 1e-12;

// ---- helpers ------------------------------------------------------------------------

mesh::Mesh surfaceMesh(const model::Model& m, double size) {
  driver::PipelineOptions opt;
  opt.surface.size = size;
  opt.fillVolume = false;
  return driver::runPipeline(m, opt).mesh;
}

/// Vertices classified on model entities of dimension dim, optionally only tag `tag`.
std::vector<Entity> verticesOn(const mesh::Mesh& mesh, int dim, int tag = -1) {
  std::vector<Entity> result;
  for (Entity v : mesh.entities(0)) {
    EntityId on = mesh.classification(v);
    if (on.dim == dim && (tag < 0 || on.tag == tag)) result.push_back(v);
  }
  return result;
}

/// Boundary triangles at a vertex.
int trianglesAt(const mesh::Mesh& mesh, Entity v) {
  int n = 0;
  for (Entity f : mesh.computeAdjacent(v, 2)) n += mesh.classification(f).dim == 2;
  return n;
}

/// The side of model face f that bounds a region (exactly one must).
int regionSide(const model::Model& m, int face) {
  bool plus = m.regionOf({face, +1}).has_value();
  bool minus = m.regionOf({face, -1}).has_value();
  EXPECT_NE(plus, minus) << "face " << face;
  return plus ? +1 : -1;
}

/// Every use of the manifold bounds one and the same region; returns it.
int regionOfManifold(const mesh::Mesh& mesh, const model::Model& m, const MeshManifold& man) {
  std::set<int> regions;
  for (const MeshFaceUse& u : man.uses) {
    auto r = m.regionOf(layers::modelUseOf(mesh, u));
    EXPECT_TRUE(r.has_value());
    if (r) regions.insert(*r);
  }
  EXPECT_EQ(regions.size(), 1u);
  return regions.empty() ? -1 : *regions.begin();
}

/// Subsets partition the manifolds' uses, in order.
void expectPartition(const std::vector<MeshManifold>& manifolds,
                     const std::vector<layers::FaceUseSubset>& subsets) {
  for (int i = 0; i < int(manifolds.size()); ++i) {
    std::multiset<MeshFaceUse> fromSubsets;
    for (const auto& s : subsets) {
      if (s.manifold == i) fromSubsets.insert(s.uses.begin(), s.uses.end());
      EXPECT_FALSE(s.uses.empty());
    }
    std::multiset<MeshFaceUse> all(manifolds[i].uses.begin(), manifolds[i].uses.end());
    EXPECT_EQ(fromSubsets, all) << "manifold " << i;
  }
}

int countNear(const std::vector<double>& angles, double value, double tol = kTol) {
  return int(std::count_if(angles.begin(), angles.end(),
                           [&](double a) { return std::abs(a - value) < tol; }));
}

// ---- faceUseDihedral on hand-built triangles ----------------------------------------

/// Triangle a = (O, W, A) in z = 0 (normal +z) and b = (W, O, B) sharing edge O-W along x.
struct TwoTriangles {
  mesh::Mesh mesh;
  Entity o;
  MeshFaceUse a, b;
};

TwoTriangles twoTriangles(const Vec3& bPoint) {
  TwoTriangles t;
  EntityId f0{2, 0}, f1{2, 1};
  t.o = t.mesh.createVertex(Vec3(0, 0, 0), f0);
  Entity w = t.mesh.createVertex(Vec3(1, 0, 0), f0);
  Entity pa = t.mesh.createVertex(Vec3(0, 1, 0), f0);
  Entity pb = t.mesh.createVertex(bPoint, f1);
  std::array<Entity, 3> va{t.o, w, pa}, vb{w, t.o, pb};
  t.a = {t.mesh.buildEntity(Topo::Triangle, f0, va), +1};
  t.b = {t.mesh.buildEntity(Topo::Triangle, f1, vb), +1};
  return t;
}

TEST(FaceUseDihedral, QuarterHalfAndThreeQuarterTurns) {
  struct Case {
    Vec3 b;
    double angle;
  };
  for (const Case& c : {Case{Vec3(0, 0, 1), kPi / 2}, Case{Vec3(0, -1, 0), kPi},
                        Case{Vec3(0, 0, -1), 3 * kPi / 2}, Case{Vec3(0, 1, 1), kPi / 4}}) {
    auto t = twoTriangles(c.b);
    EXPECT_NEAR(layers::faceUseDihedral(t.mesh, t.o, t.a, t.b), c.angle, kTol);
    // Consistent uses see the same wedge from either side.
    EXPECT_NEAR(layers::faceUseDihedral(t.mesh, t.o, t.b, t.a), c.angle, kTol);
    // The other sides bound the complementary wedge.
    MeshFaceUse am{t.a.face, -1}, bm{t.b.face, -1};
    EXPECT_NEAR(layers::faceUseDihedral(t.mesh, t.o, am, bm), 2 * kPi - c.angle, kTol);
    // b's loop read from O is (O, B, W): it arrives by W -> O, which a runs the other way.
    MeshFaceUse next = layers::nextUseOf(t.mesh, t.o, t.b);
    EXPECT_EQ(next, t.a);  // one other triangle on the edge: no radial choice
  }
}

TEST(FaceUseDihedral, UseAndMateAreFolded) {
  auto t = twoTriangles(Vec3(0, 0, 1));
  EXPECT_EQ(layers::faceUseDihedral(t.mesh, t.o, t.a, {t.a.face, -1}), 2 * kPi);
  // Edge O-A belongs to a only: a free edge, the traversal wraps to the mate (Fig. 5.6d).
  EXPECT_EQ(layers::nextUseOf(t.mesh, t.o, t.a), (MeshFaceUse{t.a.face, -1}));
}

// ---- hand-built corners --------------------------------------------------------------

/// Six triangles at the corner O of the octant x, y, z >= 0, two per coordinate plane,
/// classified on box faces 0, 1, 2. `convex`: the region-bounding uses face away from the
/// octant (the region is outside the corner, like flow round a box corner); otherwise they
/// face into it (the inside of a box).
struct Corner {
  model::Model box = model::makeBox(Vec3(0, 0, 0), Vec3(1, 1, 1));
  mesh::Mesh mesh;
  Entity o;
};

std::unique_ptr<Corner> octantCorner(bool convex) {
  auto c = std::make_unique<Corner>();
  c->o = c->mesh.createVertex(Vec3(0, 0, 0), EntityId{0, 0});
  auto vtx = [&](double x, double y, double z) {
    return c->mesh.createVertex(Vec3(x, y, z), EntityId{2, 0});
  };
  Entity x = vtx(1, 0, 0), y = vtx(0, 1, 0), z = vtx(0, 0, 1);
  Entity xy = vtx(1, 1, 0), yz = vtx(0, 1, 1), xz = vtx(1, 0, 1);
  // These orders have right-hand normals into the octant.
  std::array<std::array<std::array<Entity, 3>, 2>, 3> planes = {{
      {{{c->o, x, xy}, {c->o, xy, y}}},
      {{{c->o, y, yz}, {c->o, yz, z}}},
      {{{c->o, z, xz}, {c->o, xz, x}}},
  }};
  for (int f = 0; f < 3; ++f) {
    int side = regionSide(c->box, f);
    // The region use's normal is side * (+1 normal): into the octant when the +1 normal
    // points in and side is +1, or the +1 normal points out and side is -1.
    bool intoOctant = !convex;
    bool flip = (side > 0) != intoOctant;
    for (auto tri : planes[f]) {
      if (flip) std::swap(tri[1], tri[2]);
      c->mesh.buildEntity(Topo::Triangle, EntityId{2, f}, tri);
    }
  }
  return c;
}

TEST(MeshManifolds, ConvexCornerHasThreeSubsets) {
  auto c = octantCorner(/*convex=*/true);
  auto manifolds = layers::findMeshManifolds(c->mesh, c->box, c->o);
  ASSERT_EQ(manifolds.size(), 1u);
  EXPECT_TRUE(manifolds[0].closed);
  EXPECT_EQ(manifolds[0].uses.size(), 6u);
  auto angles = layers::manifoldDihedrals(c->mesh, manifolds[0]);
  ASSERT_EQ(angles.size(), 6u);
  EXPECT_EQ(countNear(angles, 3 * kPi / 2), 3);
  EXPECT_EQ(countNear(angles, kPi), 3);
  auto subsets = layers::findFaceUseSubsets(c->mesh, manifolds[0], 0);
  ASSERT_EQ(subsets.size(), 3u);
  for (const auto& s : subsets) {
    ASSERT_EQ(s.uses.size(), 2u);
    // Each subset is one coordinate plane: the convex edges are the model edges.
    EXPECT_EQ(c->mesh.classification(s.uses[0].face), c->mesh.classification(s.uses[1].face));
  }
  expectPartition(manifolds, subsets);
  // With eps = 2pi nothing is convex enough to split.
  layers::SubsetOptions all{.convexEpsilon = 2 * kPi};
  EXPECT_EQ(layers::findFaceUseSubsets(c->mesh, manifolds[0], 0, all).size(), 1u);
}

TEST(MeshManifolds, ConcaveCornerHasOneSubset) {
  auto c = octantCorner(/*convex=*/false);
  auto manifolds = layers::findMeshManifolds(c->mesh, c->box, c->o);
  ASSERT_EQ(manifolds.size(), 1u);
  EXPECT_TRUE(manifolds[0].closed);
  auto angles = layers::manifoldDihedrals(c->mesh, manifolds[0]);
  EXPECT_EQ(countNear(angles, kPi / 2), 3);
  EXPECT_EQ(countNear(angles, kPi), 3);
  EXPECT_EQ(layers::findFaceUseSubsets(c->mesh, manifolds[0], 0).size(), 1u);
}

TEST(MeshManifolds, UsablePredicateOpensTheManifold) {
  auto c = octantCorner(/*convex=*/true);
  int side0 = regionSide(c->box, 0);
  auto onlyFace0 = [](FaceUse u) { return u.face == 0; };
  auto manifolds = layers::findMeshManifolds(c->mesh, c->box, c->o, onlyFace0);
  ASSERT_EQ(manifolds.size(), 1u);
  EXPECT_FALSE(manifolds[0].closed);
  ASSERT_EQ(manifolds[0].uses.size(), 2u);
  for (const auto& u : manifolds[0].uses) {
    EXPECT_EQ(c->mesh.classification(u.face), (EntityId{2, 0}));
    EXPECT_EQ(u.side, side0);
  }
  EXPECT_EQ(layers::manifoldDihedrals(c->mesh, manifolds[0]).size(), 1u);
  EXPECT_EQ(layers::growthCurveSubsets(c->mesh, c->box, c->o, onlyFace0).size(), 1u);
  EXPECT_TRUE(layers::findMeshManifolds(c->mesh, c->box, c->o, [](FaceUse) {
                return false;
              }).empty());
}

/// A wall (four triangles in z = 0 round O, region above) and a fin (one triangle of the
/// embedded face in y = 0 above the wall) meeting along O-X; the fin's edge O-Z is free.
/// The one convex edge is the free edge (Fig. 5.8d): the manifold is bisected.
TEST(MeshManifolds, OneConvexEdgeIsBisected) {
  model::Model m = model::makeBoxWithEmbeddedFace();
  int embedded = -1, wall = -1;
  for (int f = 0; f < m.count(2); ++f) {
    if (m.faceType(f) == model::FaceType::Embedded) embedded = f;
    else if (wall < 0) wall = f;
  }
  ASSERT_GE(embedded, 0);
  mesh::Mesh mesh;
  EntityId onWall{2, wall};
  Entity o = mesh.createVertex(Vec3(0, 0, 0), onWall);
  Entity px = mesh.createVertex(Vec3(1, 0, 0), onWall);
  Entity py = mesh.createVertex(Vec3(0, 1, 0), onWall);
  Entity nx = mesh.createVertex(Vec3(-1, 0, 0), onWall);
  Entity ny = mesh.createVertex(Vec3(0, -1, 0), onWall);
  Entity pz = mesh.createVertex(Vec3(0, 0, 1), EntityId{2, embedded});
  bool up = regionSide(m, wall) > 0;  // the region use's normal must point to +z
  std::array<std::array<Entity, 3>, 4> fan = {{{o, px, py}, {o, py, nx}, {o, nx, ny}, {o, ny, px}}};
  for (auto tri : fan) {
    if (!up) std::swap(tri[1], tri[2]);
    mesh.buildEntity(Topo::Triangle, onWall, tri);
  }
  std::array<Entity, 3> fin{o, px, pz};
  Entity finTri = mesh.buildEntity(Topo::Triangle, EntityId{2, embedded}, fin);

  auto manifolds = layers::findMeshManifolds(mesh, m, o);
  ASSERT_EQ(manifolds.size(), 1u);
  EXPECT_TRUE(manifolds[0].closed);
  ASSERT_EQ(manifolds[0].uses.size(), 6u);
  auto angles = layers::manifoldDihedrals(mesh, manifolds[0]);
  EXPECT_EQ(countNear(angles, kPi / 2), 2);
  EXPECT_EQ(countNear(angles, kPi), 3);
  EXPECT_EQ(countNear(angles, 2 * kPi), 1);
  auto subsets = layers::findFaceUseSubsets(mesh, manifolds[0], 0);
  ASSERT_EQ(subsets.size(), 2u);
  // Bisected by angle: pi/2 of fin + pi of wall on each side (3 uses each).
  for (const auto& s : subsets) {
    ASSERT_EQ(s.uses.size(), 3u);
    EXPECT_EQ(std::count_if(s.uses.begin(), s.uses.end(),
                            [&](const MeshFaceUse& u) { return u.face == finTri; }),
              1);
  }
  EXPECT_EQ(subsets[0].uses.front().face, finTri);
  EXPECT_EQ(subsets[1].uses.back().face, finTri);
  expectPartition(manifolds, subsets);
}

// ---- real surface meshes -------------------------------------------------------------

TEST(MeshManifolds, BoxVerticesFromInside) {
  model::Model box = model::makeBox(Vec3(0, 0, 0), Vec3(1, 1, 1));
  mesh::Mesh mesh = surfaceMesh(box, 0.3);
  // Seen from the box's region every model edge is an inside corner (pi/2): the whole
  // manifold shares one growth curve at corners, edges and faces alike.
  for (int dim : {0, 1, 2}) {
    auto verts = verticesOn(mesh, dim);
    ASSERT_FALSE(verts.empty()) << dim;
    for (Entity v : verts) {
      auto manifolds = layers::findMeshManifolds(mesh, box, v);
      ASSERT_EQ(manifolds.size(), 1u);
      EXPECT_TRUE(manifolds[0].closed);
      EXPECT_EQ(int(manifolds[0].uses.size()), trianglesAt(mesh, v));
      regionOfManifold(mesh, box, manifolds[0]);
      auto angles = layers::manifoldDihedrals(mesh, manifolds[0]);
      int modelEdges = dim == 0 ? 3 : dim == 1 ? 2 : 0;
      EXPECT_EQ(countNear(angles, kPi / 2, 1e-9), modelEdges);
      EXPECT_EQ(countNear(angles, kPi, 1e-9), int(angles.size()) - modelEdges);
      auto subsets = layers::findFaceUseSubsets(mesh, manifolds[0], 0);
      EXPECT_EQ(subsets.size(), 1u);
    }
  }
  // One growth curve per surface vertex.
  EXPECT_EQ(int(layers::growthCurveSubsetsOfMesh(mesh, box).size()), mesh.count(Topo::Vertex));
}

TEST(MeshManifolds, CylinderLateralFace) {
  model::Model cyl = model::makeCylinder(1.0, 2.0);
  mesh::Mesh mesh = surfaceMesh(cyl, 0.3);
  int lateral = -1;
  for (int f = 0; f < cyl.count(2); ++f) {
    if (std::abs(cyl.measure({2, f}) - 2 * kPi * 2.0) < 1e-6) lateral = f;
  }
  ASSERT_GE(lateral, 0);
  auto verts = verticesOn(mesh, 2, lateral);
  ASSERT_FALSE(verts.empty());
  for (Entity v : verts) {
    auto manifolds = layers::findMeshManifolds(mesh, cyl, v);
    ASSERT_EQ(manifolds.size(), 1u);
    EXPECT_TRUE(manifolds[0].closed);
    EXPECT_EQ(int(manifolds[0].uses.size()), trianglesAt(mesh, v));
    // The lateral face is smooth: every angle near pi. (Not all at most pi, though the
    // face is concave from inside: a frontal surface mesh of a cylinder is not its convex
    // hull, and diagonal edges can bulge inwards by a few degrees.)
    double sumDeficit = 0;
    for (double a : layers::manifoldDihedrals(mesh, manifolds[0])) {
      EXPECT_NEAR(a, kPi, 0.3);
      sumDeficit += kPi - a;
    }
    EXPECT_GT(sumDeficit, 0.0);  // concave on the whole from inside
    EXPECT_EQ(layers::growthCurveSubsets(mesh, cyl, v).size(), 1u);
  }
  // The seam edge vertices too (a model edge used twice by the lateral face).
  for (Entity v : verticesOn(mesh, 1)) {
    EXPECT_EQ(layers::findMeshManifolds(mesh, cyl, v).size(), 1u);
  }
}

TEST(MeshManifolds, TwoBoxesInterface) {
  model::Model m = model::makeTwoBoxes();
  mesh::Mesh mesh = surfaceMesh(m, 0.3);
  int interface = -1;
  for (int f = 0; f < m.count(2); ++f) {
    if (m.faceType(f) == model::FaceType::Interface) interface = f;
  }
  ASSERT_GE(interface, 0);
  // Inside the interface: one manifold per side, each in its own region.
  auto inside = verticesOn(mesh, 2, interface);
  ASSERT_FALSE(inside.empty());
  for (Entity v : inside) {
    auto manifolds = layers::findMeshManifolds(mesh, m, v);
    ASSERT_EQ(manifolds.size(), 2u);
    EXPECT_NE(regionOfManifold(mesh, m, manifolds[0]), regionOfManifold(mesh, m, manifolds[1]));
    for (const auto& man : manifolds) {
      EXPECT_TRUE(man.closed);
      EXPECT_EQ(int(man.uses.size()), trianglesAt(mesh, v));
      EXPECT_EQ(layers::findFaceUseSubsets(mesh, man, 0).size(), 1u);
    }
  }
  // On the interface's edges (three faces: non-manifold): one manifold per region, and the
  // geometric radial choice agrees with the model's radial order of face uses.
  int checkedRadial = 0, edgeVertices = 0;
  for (Entity v : verticesOn(mesh, 1)) {
    int e = mesh.classification(v).tag;
    if (m.upward({1, e}).size() != 3) continue;
    ++edgeVertices;
    auto manifolds = layers::findMeshManifolds(mesh, m, v);
    ASSERT_EQ(manifolds.size(), 2u);
    EXPECT_NE(regionOfManifold(mesh, m, manifolds[0]), regionOfManifold(mesh, m, manifolds[1]));
    auto radial = m.radialUses(e);
    ASSERT_EQ(radial.size(), 6u);
    for (const auto& man : manifolds) {
      EXPECT_TRUE(man.closed);
      EXPECT_EQ(layers::findFaceUseSubsets(mesh, man, 0).size(), 1u);  // pi/2 wedges
      for (size_t i = 0; i < man.uses.size(); ++i) {
        Entity edge = layers::nextEdgeOf(mesh, v, man.uses[i]);
        if (mesh.classification(edge) != EntityId{1, e}) continue;
        FaceUse cur = layers::modelUseOf(mesh, man.uses[i]);
        FaceUse nxt = layers::modelUseOf(mesh, man.uses[(i + 1) % man.uses.size()]);
        int k = -1;
        for (int j = 0; j < int(radial.size()); ++j) {
          if (radial[j].use == cur) k = j;
        }
        ASSERT_GE(k, 0);
        int n = int(radial.size());
        int partner = k % 2 == 1 ? (k + 1) % n : (k + n - 1) % n;  // same wedge
        EXPECT_EQ(nxt, radial[partner].use);
        ++checkedRadial;
      }
    }
  }
  EXPECT_GT(edgeVertices, 0);
  EXPECT_EQ(checkedRadial, 4 * edgeVertices);  // two edges per vertex, two manifolds
}

TEST(MeshManifolds, EmbeddedFace) {
  model::Model m = model::makeBoxWithEmbeddedFace();
  mesh::Mesh mesh = surfaceMesh(m, 0.15);
  int embedded = -1;
  for (int f = 0; f < m.count(2); ++f) {
    if (m.faceType(f) == model::FaceType::Embedded) embedded = f;
  }
  ASSERT_GE(embedded, 0);
  auto free = m.freeEdges(embedded);
  ASSERT_EQ(free.size(), 4u);
  // Inside the square: one manifold per side.
  auto inside = verticesOn(mesh, 2, embedded);
  ASSERT_FALSE(inside.empty());
  for (Entity v : inside) {
    auto manifolds = layers::findMeshManifolds(mesh, m, v);
    ASSERT_EQ(manifolds.size(), 2u);
    for (const auto& man : manifolds) {
      EXPECT_TRUE(man.closed);
      EXPECT_EQ(int(man.uses.size()), trianglesAt(mesh, v));
      for (const auto& u : man.uses) EXPECT_EQ(u.side, man.uses[0].side);
      EXPECT_EQ(layers::findFaceUseSubsets(mesh, man, 0).size(), 1u);
    }
    EXPECT_NE(manifolds[0].uses[0].side, manifolds[1].uses[0].side);
  }
  // On the free edges and at the square's corners: ONE manifold wrapping round the free
  // edge (Fig. 3.5b), using both sides of every triangle there; the two crossings of the
  // free edge are convex (2pi), so two subsets, one per side.
  int freeVertices = 0;
  for (Entity v : mesh.entities(0)) {
    EntityId on = mesh.classification(v);
    bool onFree = on.dim == 1 && std::count(free.begin(), free.end(), on.tag) > 0;
    bool corner = on.dim == 0 && m.upward(on).size() == 2 &&
                  std::all_of(m.upward(on).begin(), m.upward(on).end(), [&](int e) {
                    return std::count(free.begin(), free.end(), e) > 0;
                  });
    if (!onFree && !corner) continue;
    ++freeVertices;
    auto manifolds = layers::findMeshManifolds(mesh, m, v);
    ASSERT_EQ(manifolds.size(), 1u);
    EXPECT_TRUE(manifolds[0].closed);
    EXPECT_EQ(int(manifolds[0].uses.size()), 2 * trianglesAt(mesh, v));
    auto angles = layers::manifoldDihedrals(mesh, manifolds[0]);
    EXPECT_EQ(countNear(angles, 2 * kPi), 2);
    auto subsets = layers::findFaceUseSubsets(mesh, manifolds[0], 0);
    ASSERT_EQ(subsets.size(), 2u);
    for (const auto& s : subsets) {
      for (const auto& u : s.uses) EXPECT_EQ(u.side, s.uses[0].side);
    }
    EXPECT_NE(subsets[0].uses[0].side, subsets[1].uses[0].side);
    expectPartition(manifolds, subsets);
  }
  EXPECT_GT(freeVertices, 4);
  // Totals: two growth curves at every vertex of the square, one elsewhere.
  int squareVertices = 0;
  for (Entity v : mesh.entities(0)) {
    for (Entity f : mesh.computeAdjacent(v, 2)) {
      if (mesh.classification(f) == EntityId{2, embedded}) {
        ++squareVertices;
        break;
      }
    }
  }
  EXPECT_EQ(int(layers::growthCurveSubsetsOfMesh(mesh, m).size()),
            mesh.count(Topo::Vertex) + squareVertices);
}

}  // namespace
}  // namespace galm
