// Folded surface triangles (surface/SurfaceFolds.h) on fans built in code: the fold Gmsh's
// Frontal-Delaunay left at the pole of the sphere in the box at 800k wall triangles,
// unfolded by one swap; a fold that no swap inside the face can reach, reported with its
// face; a triangle whose vertices give no normal, not judged. And Gmsh's own meshes of the
// sphere: a fold swapped away, a fold left to the MeshAdapt fallback, and the benchmark's
// 800k sphere, on which Gmsh's own switch to MeshAdapt ran for hours, finished with no folds.
#include <gtest/gtest.h>

#include <cmath>
#include <iostream>
#include <sstream>

#include "common/Log.h"
#include "mesh/Mesh.h"
#include "mesh/Quality.h"
#include "model/Construct.h"
#include "model/Model.h"
#include "surface/SurfaceFolds.h"
#include "surface/SurfaceMesher.h"

using namespace galm;
using mesh::Entity;
using mesh::Topo;

namespace {

constexpr int kFace = 3;
const EntityId kOnFace{2, kFace};

Vec3 atAngle(double degrees) {
  const double a = degrees * M_PI / 180.0;
  return Vec3(std::cos(a), std::sin(a), 0.0);
}

// The face is the plane z = 0 with normal +z; the pole (a model vertex) gives none.
surface::FaceNormalAt planeNormals(const mesh::Mesh& m) {
  return [&m](int face, Entity v) -> Vec3 {
    EXPECT_EQ(face, kFace);
    return m.classification(v).dim == 0 ? Vec3::Zero() : Vec3(0, 0, 1);
  };
}

// The pole's fan as Gmsh made it (the ring's angles in degrees, from the run): four
// triangles cover -89.4 .. 74.4 degrees counter-clockwise, and the fifth, (pole, 74.4,
// -89.4), runs back over them clockwise; the wedge from 74.4 round to 270.6 is covered by a
// triangle beyond the ring, (b, a, x), with x at 180 degrees.
struct PoleFan {
  mesh::Mesh m;
  Entity pole, a, b, x;
  Entity folded;
  PoleFan() {
    pole = m.createVertex(Vec3::Zero(), EntityId{0, 8});
    std::vector<Entity> ring;
    for (double deg : {-89.4, -60.0, 0.0, 44.3, 74.4}) ring.push_back(m.createVertex(atAngle(deg), kOnFace));
    b = ring.front();
    a = ring.back();
    x = m.createVertex(1.2 * atAngle(180.0), kOnFace);
    for (size_t i = 0; i + 1 < ring.size(); ++i) {
      std::array<Entity, 3> t{pole, ring[i], ring[i + 1]};
      m.buildEntity(Topo::Triangle, kOnFace, t);
    }
    std::array<Entity, 3> back{pole, a, b}, beyond{b, a, x};
    folded = m.buildEntity(Topo::Triangle, kOnFace, back);
    m.buildEntity(Topo::Triangle, kOnFace, beyond);
  }
};

}  // namespace

TEST(SurfaceFolds, TheFoldAtASpheresPoleIsUnfoldedByOneSwap) {
  PoleFan fan;
  const auto normal = planeNormals(fan.m);
  ASSERT_TRUE(surface::isFolded(fan.m, fan.folded, normal));
  ASSERT_EQ(surface::foldedTriangles(fan.m, normal).size(), 1u) << "only the backward triangle is folded";
  const int before = fan.m.count(Topo::Triangle);

  const surface::FoldStats s = surface::unfoldTriangles(fan.m, normal);
  EXPECT_EQ(s.folded, 1);
  EXPECT_EQ(s.swaps, 1);
  EXPECT_EQ(s.left, 0);
  EXPECT_TRUE(s.facesLeft.empty());
  EXPECT_EQ(fan.m.count(Topo::Triangle), before);
  EXPECT_FALSE(fan.m.findEdge(fan.a, fan.b).valid()) << "the edge passing by the pole is swapped";
  EXPECT_TRUE(fan.m.findEdge(fan.pole, fan.x).valid()) << "for the edge from the pole across the empty wedge";
  for (Entity t : fan.m.entities(2)) {
    if (t.topo != Topo::Triangle) continue;
    auto v = fan.m.vertices(t);
    EXPECT_GT(mesh::triangleNormal(fan.m.point(v[0]), fan.m.point(v[1]), fan.m.point(v[2])).z(), 0.0)
        << "every triangle faces along the face's normal";
    EXPECT_EQ(fan.m.classification(t), kOnFace);
  }
}

TEST(SurfaceFolds, AFoldNoSwapInsideTheFaceCanReachIsReportedWithItsFace) {
  mesh::Mesh m;
  const EntityId onEdge{1, 0};
  Entity p = m.createVertex(Vec3(0, 0, 0), onEdge), q = m.createVertex(Vec3(1, 0, 0), onEdge);
  Entity r = m.createVertex(Vec3(0, 1, 0), onEdge);
  for (auto [u, w] : {std::array{p, q}, {q, r}, {r, p}}) {
    std::array<Entity, 2> e{u, w};
    m.buildEntity(Topo::Edge, onEdge, e);  // every edge on a model edge: none may be swapped
  }
  std::array<Entity, 3> backwards{p, r, q};
  m.buildEntity(Topo::Triangle, kOnFace, backwards);
  const surface::FoldStats s = surface::unfoldTriangles(m, planeNormals(m));
  EXPECT_EQ(s.folded, 1);
  EXPECT_EQ(s.swaps, 0);
  EXPECT_EQ(s.left, 1);
  EXPECT_EQ(s.facesLeft, std::vector<int>{kFace});
}

TEST(SurfaceFolds, ATriangleWhoseVerticesGiveNoNormalIsNotJudged) {
  mesh::Mesh m;
  const EntityId atVertex{0, 0};
  Entity p = m.createVertex(Vec3(0, 0, 0), atVertex), q = m.createVertex(Vec3(1, 0, 0), atVertex);
  Entity r = m.createVertex(Vec3(0, 1, 0), atVertex);
  std::array<Entity, 3> backwards{p, r, q};
  const Entity t = m.buildEntity(Topo::Triangle, kOnFace, backwards);
  EXPECT_FALSE(surface::isFolded(m, t, planeNormals(m)));
  EXPECT_EQ(surface::unfoldTriangles(m, planeNormals(m)).folded, 0);
}

namespace {

// The sphere in the box of galm-bench-perf (diameter 2 in [-3, 3]^3), its face meshed at
// wall size h, in the canonical copy, as galm mesh does by default.
struct SphereRun {
  model::Model model = model::makeSphereInBox(1.0, 3.0);
  int sphere = -1;
  std::string log;
  mesh::Mesh m;
  SphereRun(double h, int swapPasses) {
    for (int f = 0; f < model.count(2); ++f)
      if (model.centroid(EntityId{2, f}).norm() < 1.5) sphere = f;
    surface::SurfaceOptions o;
    o.size = 1.0;
    o.elementsPerCircle = 0;
    o.faceSizes[sphere] = h;
    o.folds.passes = swapPasses;
    std::ostringstream out;
    m = surface::meshSurface(model, o, Logger(&out));
    log = out.str();
    std::cout << log;
  }
  // The model's normals, as galm's surface mesher takes them.
  surface::FaceNormalAt normal() const {
    return [this](int face, Entity v) -> Vec3 {
      const EntityId on = m.classification(v);
      if (on.dim == 0) return Vec3::Zero();
      const Vec2 uv = on == EntityId{2, face} ? m.param(v) : model.closestPointOnFace(face, m.point(v)).param;
      return model.normal(FaceUse{face, +1}, uv);
    };
  }
  int trianglesOnSphere() const {
    int n = 0;
    for (Entity t : m.entities(2)) n += t.topo == Topo::Triangle && m.classification(t) == EntityId{2, sphere};
    return n;
  }
};

// The sphere's area over an equilateral triangle's of edge h: 4 pi / (sqrt(3)/4 h^2).
double equilateralCount(double h) { return 4 * M_PI / (std::sqrt(3.0) / 4 * h * h); }

// A wall size where Frontal-Delaunay folds one triangle at a pole, about 7,000 triangles:
// found by a sweep of sizes 0.08 * 0.985^k, here k = 9 (multiplied out as the sweep did).
double foldingSize() {
  double h = 0.08;
  for (int k = 0; k < 9; ++k) h *= 0.985;
  return h;
}
const double kFoldingSize = foldingSize();

}  // namespace

TEST(SurfaceFolds, TheFoldGmshLeavesAtAPoleOfTheSphereIsSwappedAway) {
  SphereRun run(kFoldingSize, surface::FoldOptions{}.passes);
  EXPECT_NE(run.log.find("1 folded triangle(s) (facing against their model face), 1 unfolded by edge swaps"),
            std::string::npos);
  EXPECT_EQ(run.log.find("MeshAdapt"), std::string::npos);
  EXPECT_TRUE(surface::foldedTriangles(run.m, run.normal()).empty());
  EXPECT_GT(run.trianglesOnSphere(), 0.5 * equilateralCount(kFoldingSize));
  EXPECT_LT(run.trianglesOnSphere(), 1.5 * equilateralCount(kFoldingSize));
}

TEST(SurfaceFolds, AFaceTheSwapsLeaveFoldedIsMeshedAgainWithMeshAdapt) {
  SphereRun run(kFoldingSize, 0);  // no swaps: the fold is left to the fallback
  EXPECT_NE(run.log.find("1 folded triangle(s) left on model face(s) " + std::to_string(run.sphere) +
                         ": meshing them again with MeshAdapt"),
            std::string::npos);
  EXPECT_TRUE(surface::foldedTriangles(run.m, run.normal()).empty());
  EXPECT_GT(run.trianglesOnSphere(), 0.5 * equilateralCount(kFoldingSize));
  EXPECT_LT(run.trianglesOnSphere(), 1.5 * equilateralCount(kFoldingSize));
}

// The benchmark's sphere800k case (wall size 0.00611659): Gmsh's switch to MeshAdapt there
// did not finish in 20 minutes. The mesh must come back, within the test's timeout, with
// every triangle facing along its face's +1 normal.
TEST(SurfaceFolds, TheSphereOfTheBenchmarkAt800kWallTrianglesMeshesWithoutFolds) {
  constexpr double h = 0.00611659;
  SphereRun run(h, surface::FoldOptions{}.passes);
  EXPECT_TRUE(surface::foldedTriangles(run.m, run.normal()).empty());
  EXPECT_GT(run.trianglesOnSphere(), 0.5 * equilateralCount(h));
  EXPECT_LT(run.trianglesOnSphere(), 1.5 * equilateralCount(h));
}
