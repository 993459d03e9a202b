// Thin sections (thesis ch. 11-14): the wedge rules of 12.3, the opposite vertex search,
// and the refinement of a plate (Fig. 14.1) and a ring (Fig. 14.2) through the thickness.

#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <numbers>
#include <numeric>

#include "ThinMeshes.h"
#include "common/Predicates.h"
#include "mesh/Quality.h"
#include "mesh/Verify.h"
#include "model/Construct.h"
#include "mesh/Modify.h"
#include "thin/CentroidSplit.h"
#include "thin/DiagonalDirections.h"
#include "thin/ModelGeometry.h"
#include "thin/OppositeMatching.h"
#include "thin/OppositeVertices.h"
#include "thin/StarVertices.h"
#include "thin/Thicken.h"
#include "thin/Waves.h"
#include "thin/WedgeSweep.h"

namespace galm::thin {
namespace {

using mesh::Entity;
using mesh::Topo;

// One side of a wedge in the thesis' terms: diagonal or zigzag, with its direction
// (+: the first path of the side, taken counter-clockwise round the base, steps first).
struct SideSpec {
  bool diagonal;
  bool plus;
};

SideOrder make(const SideSpec& s, int n) {
  return s.diagonal ? diagonalSide(n, s.plus) : zigzagSide(std::vector<bool>(n, s.plus));
}

// Rules 1-3 of 12.3 (n = 2) and the corollary (n > 2), as the thesis states them.
bool rulesSayValid(const std::array<SideSpec, 3>& w, int n) {
  std::vector<bool> all, diag, zig;
  for (const SideSpec& s : w) {
    all.push_back(s.plus);
    (s.diagonal ? diag : zig).push_back(s.plus);
  }
  auto allSame = [](const std::vector<bool>& v) {
    return std::all_of(v.begin(), v.end(), [&](bool b) { return b == v[0]; });
  };
  if (allSame(all)) return false;                          // Rule 1
  if (diag.size() >= 2 && allSame(diag)) return false;     // Rule 2
  if (zig.size() == 2) {
    if (n > 2) return false;                               // corollary
    if (!allSame(zig)) return false;                       // Rule 3
  }
  return true;
}

std::vector<std::array<SideSpec, 3>> everyWedge() {
  std::vector<std::array<SideSpec, 3>> out;
  for (int code = 0; code < 64; ++code) {
    std::array<SideSpec, 3> w;
    for (int s = 0; s < 3; ++s) w[s] = {bool((code >> (2 * s)) & 1), bool((code >> (2 * s + 1)) & 1)};
    out.push_back(w);
  }
  return out;
}

TEST(WedgeRules, RulesOneToThreeDecideEveryTwoLayerWedge) {
  int valid = 0;
  for (const auto& w : everyWedge()) {
    auto sweep = sweepOrder(make(w[0], 2), make(w[1], 2), make(w[2], 2), {2, 2, 2});
    EXPECT_EQ(sweep.has_value(), rulesSayValid(w, 2));
    valid += sweep.has_value();
  }
  EXPECT_GT(valid, 0);
  EXPECT_LT(valid, 64);
}

TEST(WedgeRules, CorollaryTwoZigzagsAndADiagonalNeverFitAboveTwoLayers) {
  for (int n : {3, 4, 6}) {
    int twoZigzagOneDiagonal = 0;
    for (const auto& w : everyWedge()) {
      auto sweep = sweepOrder(make(w[0], n), make(w[1], n), make(w[2], n), {n, n, n});
      EXPECT_EQ(sweep.has_value(), rulesSayValid(w, n)) << "n = " << n;
      int diagonals = w[0].diagonal + w[1].diagonal + w[2].diagonal;
      if (diagonals == 1) {
        ++twoZigzagOneDiagonal;
        EXPECT_FALSE(sweep.has_value());
      }
    }
    EXPECT_EQ(twoZigzagOneDiagonal, 24);
  }
}

TEST(WedgeRules, OneLayerWedgeIsInvalidExactlyWhenItsDiagonalsAreCyclic) {
  int valid = 0;
  for (int code = 0; code < 8; ++code) {
    SideOrder s[3];
    for (int k = 0; k < 3; ++k) s[k] = (code >> k) & 1 ? SideOrder{0, 1} : SideOrder{1, 0};
    bool ok = sweepOrder(s[0], s[1], s[2], {1, 1, 1}).has_value();
    EXPECT_EQ(ok, code != 0 && code != 7);
    valid += ok;
  }
  EXPECT_EQ(valid, 6);
}

// Every sweep is a true tetrahedronization of a right prism stack: all tets positive
// (once ordered) with one orientation, and their volumes add up to the prism's.
TEST(WedgeSweep, EverySweepTilesAPrismStack) {
  const int n = 3;
  const Vec3 base[3] = {{0, 0, 0}, {1, 0, 0}, {0.3, 0.9, 0}};
  auto at = [&](int path, int level) -> Vec3 { return base[path] + Vec3(0, 0, 0.1 * level); };
  int checked = 0;
  for (const auto& w : everyWedge()) {
    auto sweep = sweepOrder(make(w[0], n), make(w[1], n), make(w[2], n), {n, n, n});
    if (!sweep) continue;
    double sum = 0;
    int positive = 0;
    for (const auto& t : sweepTets(*sweep)) {
      double o = tetVolume(at(t[0][0], t[0][1]), at(t[1][0], t[1][1]), at(t[2][0], t[2][1]),
                           at(t[3][0], t[3][1]));
      ASSERT_NE(o, 0.0);
      positive += o > 0;
      sum += std::abs(o);
    }
    EXPECT_TRUE(positive == 0 || positive == 3 * n);
    double area = 0.5 * std::abs((base[1] - base[0]).cross(base[2] - base[0]).z());
    EXPECT_NEAR(sum, area * 0.1 * n, 1e-12);
    // The sweep reproduces the sides it was given.
    EXPECT_EQ(sideOf(*sweep, 0, 1), make(w[0], n));
    EXPECT_EQ(sideOf(*sweep, 1, 2), make(w[1], n));
    EXPECT_EQ(sideOf(*sweep, 2, 0), make(w[2], n));
    ++checked;
  }
  EXPECT_GT(checked, 10);
}

// Fig. 12.12b on the lattice: whatever the three old sides (zigzag or diagonal, either
// direction, cyclic or not), the centroid path's new sides let all three columns sweep,
// keep the old sides, and put Z's step k within level k where the old sides are zigzags.
TEST(CentroidSplit, EveryWedgeSplitAtItsCentroidSweeps) {
  for (int n = 1; n <= 4; ++n) {
    int cyclic = 0;
    for (const auto& w : everyWedge()) {
      std::array<SideOrder, 3> outer{make(w[0], n), make(w[1], n), make(w[2], n)};
      if (!sweepOrder(outer[0], outer[1], outer[2], {n, n, n})) ++cyclic;
      std::optional<CentroidSplitSides> split = centroidSplitSides(outer, n);
      ASSERT_TRUE(split.has_value());
      for (int i = 0; i < 3; ++i) {
        const auto& sd = split->sides[i];
        EXPECT_EQ(sd[0], outer[i]);
        auto sweep = sweepOrder(sd[0], sd[1], sd[2], {n, n, n});
        ASSERT_TRUE(sweep.has_value()) << "n " << n << " column " << i;
        EXPECT_EQ(sideOf(*sweep, 0, 1), outer[i]);
      }
      // The new sides agree where two columns share them: (P_i+1, Z) of column i is
      // (Z, P_i+1) of column i + 1 read the other way.
      for (int i = 0; i < 3; ++i) {
        SideOrder mine = split->sides[i][1], theirs = split->sides[(i + 1) % 3][2];
        for (uint8_t& x : theirs) x = 1 - x;
        EXPECT_EQ(mine, theirs);
      }
      bool allZigzag = !w[0].diagonal && !w[1].diagonal && !w[2].diagonal;
      if (allZigzag)
        for (int j = 0; j < 3; ++j)
          for (int k = 0; k < n; ++k) {
            EXPECT_GE(split->before[j][k], k);
            EXPECT_LE(split->before[j][k], k + 1);
          }
    }
    EXPECT_GT(cyclic, 0);  // the split is needed for some of them
  }
  EXPECT_FALSE(centroidSplitSides({SideOrder{0, 1}, SideOrder{0}, SideOrder{0, 1}}, 1));
}

// Waves on a column graph: a row of three columns, a fixed side at one end and a free
// boundary side at the other, makes one wave through all three; without the boundary side
// the first column has no route.
TEST(Waves, AFixedSideIsRoutedToTheNearestFreeBoundarySide) {
  using T = SideType;
  // Column 0's side 1 meets column 1's side 2; column 1's side 0 meets column 2's side 1.
  std::map<std::pair<int, int>, std::pair<int, int>> link{
      {{0, 1}, {1, 2}}, {{1, 2}, {0, 1}}, {{1, 0}, {2, 1}}, {{2, 1}, {1, 0}}};
  WaveGraph g;
  g.columns = {{{T::Constrained, T::Shared, T::Constrained}, true},
               {{T::Shared, T::Constrained, T::Shared}, true},
               {{T::Constrained, T::Shared, T::Boundary}, true}};
  g.across = [&](int c, int s) {
    auto it = link.find({c, s});
    return it == link.end() ? std::pair{-1, -1} : it->second;
  };
  WaveRouting r = routeWaves(g);
  EXPECT_EQ(r.waves, 1);
  EXPECT_TRUE(r.failed.empty());
  EXPECT_EQ(r.steps[0].next, 1);
  EXPECT_EQ(r.steps[0].exit, 1);
  EXPECT_EQ(r.steps[1].entry, 2);
  EXPECT_EQ(r.steps[1].exit, 0);
  EXPECT_EQ(r.steps[1].next, 2);
  EXPECT_EQ(r.steps[2].entry, 1);
  EXPECT_EQ(r.steps[2].exit, 2);
  EXPECT_EQ(r.steps[2].next, -1);
  g.columns[2].type[2] = T::Constrained;  // closed: no free boundary side anywhere
  r = routeWaves(g);
  EXPECT_EQ(r.waves, 0);
  EXPECT_EQ(r.failed, (std::vector<int>{0, 1, 2}));
  g.columns[2].type[2] = T::Boundary;
  // Looking no farther than two columns, column 0 does not reach the boundary side, but
  // column 1 (fixed on its side 1) does, through column 2.
  r = routeWaves(g, /*maxColumns*/ 2);
  EXPECT_EQ(r.failed, (std::vector<int>{0}));
  EXPECT_EQ(r.waves, 1);
  EXPECT_EQ(r.steps[1].entry, 1);
  EXPECT_EQ(r.steps[1].next, 2);
}

TEST(PathLevels, UniformAndClustered) {
  auto u = pathLevels(4, 1.0);
  ASSERT_EQ(u.size(), 5u);
  for (int i = 0; i <= 4; ++i) EXPECT_NEAR(u[i], i / 4.0, 1e-15);
  auto c = pathLevels(4, 2.0);
  EXPECT_NEAR(c[0], 0.0, 1e-15);
  EXPECT_NEAR(c[4], 1.0, 1e-15);
  EXPECT_NEAR((c[2] - c[1]) / (c[1] - c[0]), 2.0, 1e-12);  // middle twice the wall height
  EXPECT_NEAR(c[2], 0.5, 1e-12);                           // symmetric
}

// ---- the plate of Fig. 14.1 --------------------------------------------------------

struct Plate {
  model::Model model;
  mesh::Mesh mesh;
};

// The walls of a plate over a grid of (cells + 1)^2 points on a square `size` wide, t
// thick: point i + (cells + 1) j at z = 0 (lo) and z = t (hi).
struct GridWalls {
  std::vector<Vec3> lo, hi;
};
GridWalls gridWalls(int cells, double size, double t) {
  GridWalls w;
  for (int j = 0; j <= cells; ++j)
    for (int i = 0; i <= cells; ++i) {
      Vec3 x(size * i / cells, size * j / cells, 0);
      w.lo.push_back(x);
      w.hi.push_back(x + Vec3(0, 0, t));
    }
  return w;
}

Plate makePlate(int cells, double size, double t) {
  Plate p{model::makeBox(Vec3(0, 0, 0), Vec3(size, size, t)), {}};
  GridWalls w = gridWalls(cells, size, t);
  p.mesh = test::extrudedMesh(p.model, w.lo, w.hi, test::gridTriangles(cells, cells), t / 10);
  return p;
}

// Refines p through the thickness to 4 edges along the deficient paths of s; fails if
// the mesh is not valid after.
StackResult refineToFour(Plate& p, const OppositeSearch& s) {
  StackOptions o;
  o.through = 4;
  StackResult r = refineThroughThickness(p.mesh, p.model, s, o);
  if (mesh::VerifyReport v = mesh::verify(p.mesh); !v.ok()) ADD_FAILURE() << v.summary();
  return r;
}

// Fails for every tet of m whose volume is not positive.
void expectPositiveTets(const mesh::Mesh& m) {
  for (Entity tet : m.entities(3)) {
    mesh::EntityList v = m.vertices(tet);
    EXPECT_GT(tetVolume(m.point(v[0]), m.point(v[1]), m.point(v[2]), m.point(v[3])), 0)
        << "tet " << tet.index;
  }
}

// The model face of the box at z = z0.
int faceAtZ(const model::Model& m, double z0) {
  for (int f = 0; f < m.count(2); ++f)
    if (std::abs(m.centroid({2, f}).z() - z0) < 1e-9) return f;
  return -1;
}

TEST(OppositeVertices, PlateVerticesFindTheVertexBelowThemAcrossOneEdge) {
  Plate p = makePlate(4, 4.0, 0.25);
  ASSERT_TRUE(mesh::verify(p.mesh).ok());
  ASSERT_EQ(p.mesh.count(Topo::Tet), 96);  // the thesis' initial plate
  int top = faceAtZ(p.model, 0.25), bottom = faceAtZ(p.model, 0.0);
  OppositeOptions o;
  o.through = 4;
  OppositeSearch s = findOppositeVertices(p.mesh, p.model, o);
  int onTop = 0;
  for (const OppositeVertex& ov : s.vertices) {
    if (ov.face != top) continue;
    ++onTop;
    ASSERT_TRUE(ov.opposite.valid()) << "vertex " << ov.vertex.index;
    EXPECT_EQ(ov.oppositeFace, bottom);
    Vec3 d = p.mesh.point(ov.opposite) - p.mesh.point(ov.vertex);
    EXPECT_NEAR(d.x(), 0, 1e-12);
    EXPECT_NEAR(d.y(), 0, 1e-12);
    EXPECT_EQ(ov.shortest, 1);
    EXPECT_TRUE(ov.deficient(4));
  }
  EXPECT_EQ(onTop, 25);
  EXPECT_EQ(s.minThrough, 1);
  // A side wall's vertices look across the whole plate, 4 edges wide: not deficient.
  for (const OppositeVertex& ov : s.vertices)
    if (ov.face != top && ov.face != bottom && ov.opposite.valid()) {
      EXPECT_GE(ov.shortest, 4);
    }
}

// Every vertex of the two big faces has >= n edges to the opposite face.
void expectThrough(const Plate& p, int n, int faceA, int faceB) {
  OppositeOptions o;
  o.through = n;
  OppositeSearch s = findOppositeVertices(p.mesh, p.model, o);
  int checked = 0;
  for (const OppositeVertex& ov : s.vertices) {
    if (ov.face != faceA && ov.face != faceB) continue;
    ASSERT_TRUE(ov.opposite.valid()) << "vertex " << ov.vertex.index;
    EXPECT_GE(ov.shortest, n) << "vertex " << ov.vertex.index;
    ++checked;
  }
  EXPECT_GT(checked, 0);
}

double maxDihedral(const mesh::Mesh& m) {
  double worst = 0;
  for (Entity t : m.entities(3)) {
    mesh::EntityList v = m.vertices(t);
    worst = std::max(worst, mesh::tetMaxDihedralAngle(m.point(v[0]), m.point(v[1]),
                                                      m.point(v[2]), m.point(v[3])));
  }
  return worst;
}

double totalVolume(const mesh::Mesh& m) {
  double sum = 0;
  for (Entity t : m.entities(3)) {
    mesh::EntityList v = m.vertices(t);
    sum += tetVolume(m.point(v[0]), m.point(v[1]), m.point(v[2]), m.point(v[3]));
  }
  return sum;
}

TEST(Thicken, PlateOneElementThickGetsFourThroughTheThickness) {
  Plate p = makePlate(4, 4.0, 0.25);
  ThickenOptions o;
  o.through = 4;
  ThickenReport r = thicken(p.mesh, p.model, o);
  ASSERT_TRUE(mesh::verify(p.mesh).ok()) << mesh::verify(p.mesh).summary();
  ASSERT_EQ(r.bodies.size(), 1u);
  EXPECT_TRUE(r.bodies[0].remeshed) << r.bodies[0].reason;  // the plate is thin everywhere
  EXPECT_EQ(r.bodies[0].columns, 32);
  EXPECT_EQ(r.bodies[0].sides.size(), 4u);
  EXPECT_EQ(p.mesh.count(Topo::Tet), 384);  // as the thesis' refined plate
  EXPECT_EQ(r.before.minThrough, 1);
  EXPECT_EQ(r.after.deficient, 0);
  EXPECT_EQ(r.after.minThrough, 4);
  expectThrough(p, 4, faceAtZ(p.model, 0.25), faceAtZ(p.model, 0.0));
  expectPositiveTets(p.mesh);
  double after = maxDihedral(p.mesh);
  EXPECT_LE(after, 96.0 + 1e-9);
}

}  // namespace
}  // namespace galm::thin

namespace galm::thin {
namespace {

// ---- the ring of Fig. 14.2 -----------------------------------------------------------

Plate makeRing(int around, int up, double rIn, double rOut, double h) {
  Plate p{model::makeRing(rIn, rOut, h), {}};
  std::vector<Vec3> lo, hi;
  for (int j = 0; j <= up; ++j)
    for (int i = 0; i < around; ++i) {
      double a = 2 * std::numbers::pi * i / around, z = h * j / up;
      lo.push_back(Vec3(rIn * std::cos(a), rIn * std::sin(a), z));
      hi.push_back(Vec3(rOut * std::cos(a), rOut * std::sin(a), z));
    }
  p.mesh = test::extrudedMesh(p.model, lo, hi, test::gridTriangles(around, up, true),
                              0.2 * (rOut - rIn));
  return p;
}

// The model face that is a cylinder of radius r about z.
int cylinderFace(const model::Model& m, double r) {
  for (int f = 0; f < m.count(2); ++f) {
    model::ClosestPoint c = m.closestPointOnFace(f, Vec3(r, 0, 0.5));
    model::ClosestPoint d = m.closestPointOnFace(f, Vec3(0, -r, 0.7));
    if ((c.point - Vec3(r, 0, 0.5)).norm() < 1e-7 && (d.point - Vec3(0, -r, 0.7)).norm() < 1e-7)
      return f;
  }
  return -1;
}

TEST(Thicken, RingGetsFourThroughItsWall) {
  Plate p = makeRing(24, 4, 1.0, 1.1, 1.0);
  ASSERT_TRUE(mesh::verify(p.mesh).ok()) << mesh::verify(p.mesh).summary();
  const int tets = p.mesh.count(Topo::Tet);
  EXPECT_EQ(tets, 24 * 4 * 2 * 3);
  int inner = cylinderFace(p.model, 1.0), outer = cylinderFace(p.model, 1.1);
  ASSERT_GE(inner, 0);
  ASSERT_GE(outer, 0);
  ThickenOptions o;
  o.through = 4;
  ThickenReport r = thicken(p.mesh, p.model, o);
  ASSERT_TRUE(mesh::verify(p.mesh).ok()) << mesh::verify(p.mesh).summary();
  ASSERT_EQ(r.bodies.size(), 1u);
  EXPECT_TRUE(r.bodies[0].remeshed) << r.bodies[0].reason;
  EXPECT_EQ(r.bodies[0].columns, 24 * 4 * 2);
  EXPECT_EQ(r.bodies[0].sides.size(), 2u);  // the annular ends
  EXPECT_EQ(p.mesh.count(Topo::Tet), 4 * tets);
  EXPECT_EQ(r.after.deficient, 0);
  expectThrough(p, 4, inner, outer);
  // New vertices on the annular end faces lie on them; those inside lie between the walls.
  for (Entity v : p.mesh.entities(0)) {
    const Vec3& x = p.mesh.point(v);
    double rad = std::hypot(x.x(), x.y());
    EXPECT_GE(rad, 1.0 - 1e-9);
    EXPECT_LE(rad, 1.1 + 1e-9);
    EntityId on = p.mesh.classification(v);
    if (on.dim == 2) {
      model::ClosestPoint c = p.model.closestPointOnFace(on.tag, x);
      EXPECT_LT((c.point - x).norm(), 1e-9);
    }
  }
  double after = maxDihedral(p.mesh);
  EXPECT_LE(after, 150.0);
}

}  // namespace
}  // namespace galm::thin

namespace galm::thin {
namespace {

// ---- 12.3.2: fixing invalid wedge configurations (Fig. 12.11) ------------------------

using Q = DirectionProblem::Quad;
using W = DirectionProblem::Wedge;

bool allValid(const DirectionProblem& p) {
  for (size_t w = 0; w < p.wedges.size(); ++w)
    if (isCyclic(p, int(w))) return false;
  return true;
}

TEST(DiagonalDirections, OneFlipFixesAWedgeWhenTheNeighbourStaysValid) {  // Fig. 12.11a
  DirectionProblem p;
  p.quads = {Q{true, true}, Q{true, true}, Q{true, false}, Q{false, true}, Q{true, true}};
  p.wedges = {W{{0, 1, 2}, {true, true, true}}, W{{2, 3, 4}, {false, true, true}}};
  ASSERT_TRUE(isCyclic(p, 0));
  ASSERT_FALSE(isCyclic(p, 1));
  DirectionResult r = resolveDirections(p);
  EXPECT_EQ(r.flips, 1);
  EXPECT_TRUE(r.unresolved.empty());
  EXPECT_TRUE(allValid(p));
}

TEST(DiagonalDirections, TwoInvalidWedgesCancelOnTheirCommonQuad) {  // Fig. 12.11b
  DirectionProblem p;
  p.quads = {Q{true, true}, Q{true, true}, Q{true, false}, Q{false, true}, Q{false, true}};
  p.wedges = {W{{0, 1, 2}, {true, true, true}}, W{{2, 3, 4}, {false, true, true}}};
  ASSERT_TRUE(isCyclic(p, 0));
  ASSERT_TRUE(isCyclic(p, 1));
  DirectionResult r = resolveDirections(p);
  EXPECT_EQ(r.flips, 1);
  EXPECT_TRUE(allValid(p));
}

TEST(DiagonalDirections, InvalidityPropagatesToAFreeBoundaryQuad) {  // Fig. 12.11c
  // W0 - q01 - W1 - q12 - W2 - boundary quad; every other quad fixed. Flipping q01 makes
  // W1 invalid, flipping q12 makes W2 invalid, the boundary quad takes it out of the set.
  DirectionProblem p;
  p.quads = {Q{true, true},   Q{true, true},  Q{true, false},  // 0, 1 fixed; 2 = q01
             Q{true, true},   Q{true, false},                  // 3 fixed; 4 = q12
             Q{false, true},  Q{false, false, true}};          // 5 fixed; 6 boundary, free
  p.wedges = {W{{0, 1, 2}, {true, true, true}}, W{{2, 3, 4}, {false, true, true}},
              W{{4, 5, 6}, {true, true, true}}};
  ASSERT_TRUE(isCyclic(p, 0));
  ASSERT_FALSE(isCyclic(p, 1));
  ASSERT_FALSE(isCyclic(p, 2));
  DirectionResult r = resolveDirections(p);
  EXPECT_EQ(r.flips, 3);
  EXPECT_TRUE(r.unresolved.empty());
  EXPECT_TRUE(allValid(p));
  EXPECT_TRUE(p.quads[0].value && p.quads[1].value && p.quads[3].value);  // fixed ones kept
  EXPECT_FALSE(p.quads[5].value);
}

TEST(DiagonalDirections, AWedgeWithEveryQuadFixedCannotBeFixed) {  // why Fig. 12.12 exists
  DirectionProblem p;
  p.quads = {Q{true, true}, Q{true, true}, Q{true, true}};
  p.wedges = {W{{0, 1, 2}, {true, true, true}}};
  DirectionResult r = resolveDirections(p);
  EXPECT_EQ(r.flips, 0);
  ASSERT_EQ(r.unresolved.size(), 1u);
  EXPECT_EQ(r.unresolved[0], 0);
}

TEST(DiagonalDirections, AnOddNumberOfInvalidWedgesInAClosedSetLeavesOne) {
  // Three wedges in a row, every bounding quad fixed, two free quads between them, one
  // invalid wedge: flips along the row only move the invalidity (parity), so it stays.
  DirectionProblem p;
  p.quads = {Q{true, true}, Q{true, true}, Q{true, false},   // W0: 0, 1 fixed, 2 free
             Q{true, true}, Q{true, false},                  // W1: 3 fixed, 4 free
             Q{false, true}, Q{false, true}};                // W2: 5, 6 fixed
  p.wedges = {W{{0, 1, 2}, {true, true, true}}, W{{2, 3, 4}, {false, true, true}},
              W{{4, 5, 6}, {true, true, true}}};
  ASSERT_TRUE(isCyclic(p, 0));
  ASSERT_FALSE(isCyclic(p, 1));
  ASSERT_FALSE(isCyclic(p, 2));
  DirectionResult r = resolveDirections(p);
  EXPECT_EQ(r.unresolved.size(), 1u);
}

}  // namespace
}  // namespace galm::thin

namespace galm::thin {
namespace {

// ---- the column method (ch. 12) on its own -----------------------------------------

OppositeSearch searchFor(const Plate& p, int n) {
  OppositeOptions o;
  o.through = n;
  return findOppositeVertices(p.mesh, p.model, o);
}

// Fails for every vertex of the plate's two big faces (z = 0 and z = t) with a deficient
// path (fewer than n edges) left.
void expectNoDeficientOnWalls(const Plate& p, int n, double t) {
  const int top = faceAtZ(p.model, t), bottom = faceAtZ(p.model, 0);
  for (const OppositeVertex& ov : searchFor(p, n).vertices)
    if (ov.deficient(n) && (ov.face == top || ov.face == bottom))
      ADD_FAILURE() << "deficient at " << p.mesh.point(ov.vertex).transpose() << " face "
                    << ov.face << " -> " << p.mesh.point(ov.opposite).transpose() << " in "
                    << ov.shortest;
}

// The plate's vertex at x (invalid if none).
Entity vertexAt(const Plate& p, const Vec3& x) {
  for (Entity v : p.mesh.entities(0))
    if ((p.mesh.point(v) - x).norm() < 1e-12) return v;
  return Entity();
}

TEST(Columns, PlateColumnsAreSplitAndRebuiltAsStackedWedges) {
  Plate p = makePlate(4, 4.0, 0.25);
  StackOptions o;
  o.through = 4;
  StackResult r = refineThroughThickness(p.mesh, p.model, searchFor(p, 4), o);
  ASSERT_TRUE(mesh::verify(p.mesh).ok()) << mesh::verify(p.mesh).summary();
  EXPECT_EQ(r.candidateColumns, 32);
  EXPECT_EQ(r.rebuiltColumns, 32);
  EXPECT_EQ(r.splitEdges, 25 * 3);  // every vertical edge split into 4
  EXPECT_EQ(r.refusedSplits, 0);
  EXPECT_EQ(p.mesh.count(Topo::Tet), 384);
  expectThrough(p, 4, faceAtZ(p.model, 0.25), faceAtZ(p.model, 0.0));
  EXPECT_LE(maxDihedral(p.mesh), 96.0 + 1e-9);
}

// A plate already split once through its thickness (2 edges per path, every lateral quad
// in the diagonal configuration that splitting leaves, Fig. 12.4a(i)) is brought to 4 with
// every quad a zigzag (12.2.1): a rung between the paths at every level.
TEST(Columns, DiagonalQuadsOfASplitPlateBecomeZigzags) {
  Plate p = makePlate(4, 4.0, 0.25);
  const double t = 0.25;
  for (Entity e : p.mesh.entities(1)) {
    Vec3 a = p.mesh.point(p.mesh.down(e, 0)), b = p.mesh.point(p.mesh.down(e, 1));
    if (std::abs(std::abs(a.z() - b.z()) - t) > 1e-12 || std::hypot(a.x() - b.x(), a.y() - b.y()) > 1e-12)
      continue;
    EntityId on = p.mesh.classification(e);
    Vec2 uv = Vec2::Zero();
    if (on.dim == 2) uv = p.model.closestPointOnFace(on.tag, 0.5 * (a + b)).param;
    if (on.dim == 1) uv = p.model.closestPointOnEdge(on.tag, 0.5 * (a + b)).param;
    ASSERT_TRUE(mesh::splitEdge(p.mesh, e, 0.5 * (a + b), uv));
  }
  ASSERT_EQ(p.mesh.count(Topo::Tet), 192);
  OppositeSearch s = searchFor(p, 4);
  EXPECT_EQ(s.minThrough, 2);
  StackOptions o;
  o.through = 4;
  StackResult r = refineThroughThickness(p.mesh, p.model, s, o);
  ASSERT_TRUE(mesh::verify(p.mesh).ok());
  EXPECT_EQ(r.rebuiltColumns, 32);
  EXPECT_EQ(p.mesh.count(Topo::Tet), 384);
  // Rungs: for every edge of the top face, the edges between the two paths at each level.
  int rungs = 0;
  for (Entity e : p.mesh.entities(1)) {
    Vec3 a = p.mesh.point(p.mesh.down(e, 0)), b = p.mesh.point(p.mesh.down(e, 1));
    if (std::abs(a.z() - b.z()) < 1e-12 && a.z() > 1e-12 && a.z() < t - 1e-12) ++rungs;
  }
  const int topEdges = 4 * 5 * 2 + 16;  // grid edges plus one diagonal per square
  EXPECT_EQ(rungs, 3 * topEdges);
  expectThrough(p, 4, faceAtZ(p.model, 0.25), faceAtZ(p.model, 0.0));
}

// 13.1.1: the opposite vertices of a plate whose bottom mesh is shifted move under their
// reference vertices before the split, so that the columns are right prisms.
TEST(Columns, OppositeVerticesMoveUnderTheirReferenceVertices) {
  const double t = 0.25, size = 4.0;
  const int cells = 4;
  Plate p{model::makeBox(Vec3(0, 0, 0), Vec3(size, size, t)), {}};
  auto [lo, hi] = gridWalls(cells, size, t);
  for (int j = 1; j < cells; ++j)
    for (int i = 1; i < cells; ++i) lo[i + (cells + 1) * j] += Vec3(0.12 * ((i + j) % 2 ? 1 : -1), 0.09, 0);
  p.mesh = test::extrudedMesh(p.model, lo, hi, test::gridTriangles(cells, cells), t / 10);
  ASSERT_TRUE(mesh::verify(p.mesh).ok());
  StackOptions o;
  o.through = 4;
  StackResult r = refineThroughThickness(p.mesh, p.model, searchFor(p, 4), o);
  ASSERT_TRUE(mesh::verify(p.mesh).ok());
  EXPECT_EQ(r.rebuiltColumns, 32);
  // Every bottom vertex sits under a top vertex again (whichever of the two moved).
  std::vector<Vec3> top, bottom;
  for (Entity v : p.mesh.entities(0)) {
    const Vec3& x = p.mesh.point(v);
    if (std::abs(x.z()) < 1e-12) bottom.push_back(x);
    if (std::abs(x.z() - t) < 1e-12) top.push_back(x);
  }
  ASSERT_EQ(top.size(), 25u);
  ASSERT_EQ(bottom.size(), 25u);
  for (const Vec3& b : bottom) {
    double nearest = 1e300;
    for (const Vec3& a : top) nearest = std::min(nearest, std::hypot(a.x() - b.x(), a.y() - b.y()));
    EXPECT_LT(nearest, 1e-9) << b.transpose();
  }
  // Right prisms, on a wall whose triangles are those of the shifted grid.
  EXPECT_LE(maxDihedral(p.mesh), 120.0);
}

}  // namespace
}  // namespace galm::thin

namespace galm::thin {
namespace {

// 12.2.2: two adjacent vertices with the same opposite vertex. In a plate built with one
// lower vertex under two upper ones (at the middle of their edge), the columns on that edge
// end in an edge, not a face (the triangle configuration), and they are rebuilt with the
// rest: the flat tet of the sweep where the two paths meet is left out.
TEST(Columns, TriangleConfigurationWhereTwoVerticesShareTheirOpposite) {
  const double t = 0.25, size = 4.0;
  const int cells = 4;
  Plate p{model::makeBox(Vec3(0, 0, 0), Vec3(size, size, t)), {}};
  auto [lo, hi] = gridWalls(cells, size, t);
  std::vector<int> lowerOf(lo.size());
  std::iota(lowerOf.begin(), lowerOf.end(), 0);
  const int a = 1 + 5 * 2, b = 2 + 5 * 2;  // (1, 2) and (2, 2)
  lo[a] = Vec3(1.5, 2, 0);
  lowerOf[b] = a;
  p.mesh = test::extrudedMesh(p.model, lo, hi, test::gridTriangles(cells, cells), t / 10, lowerOf);
  ASSERT_TRUE(mesh::verify(p.mesh).ok()) << mesh::verify(p.mesh).summary();
  EXPECT_EQ(p.mesh.count(Topo::Tet), 96 - 2);  // the two prisms on edge ab have 2 tets each
  OppositeSearch s = searchFor(p, 4);
  Entity shared;
  int sharing = 0;
  for (const OppositeVertex& ov : s.vertices) {
    const Vec3& x = p.mesh.point(ov.vertex);
    bool isA = (x - hi[a]).norm() < 1e-12, isB = (x - hi[b]).norm() < 1e-12;
    if ((isA || isB) && ov.face == faceAtZ(p.model, t)) {
      ASSERT_TRUE(ov.opposite.valid());
      EXPECT_LT((p.mesh.point(ov.opposite) - lo[a]).norm(), 1e-12);
      ++sharing;
    }
  }
  ASSERT_EQ(sharing, 2);
  StackOptions o;
  o.through = 4;
  StackResult r = refineThroughThickness(p.mesh, p.model, s, o);
  ASSERT_TRUE(mesh::verify(p.mesh).ok()) << mesh::verify(p.mesh).summary();
  EXPECT_EQ(r.rebuiltColumns, 32);
  EXPECT_EQ(p.mesh.count(Topo::Tet), 384 - 2);  // one flat tet left out per such column
  // Nothing deficient between the walls. (The side walls see each other across the plate,
  // one bottom vertex fewer on the row y = 2: 3 edges, which the request does not cover.)
  expectNoDeficientOnWalls(p, 4, t);
  expectPositiveTets(p.mesh);
}

// Fig. 12.12, every bounding side fixed. A plate already has N edges through everywhere
// but at the vertices inside a patch in its middle, which have fewer. The columns round
// the patch's vertices are refined; those on the border face the tets around, which are
// not deficient and stay, and no wave from them reaches a free boundary side. They are
// split at the centroids of their base and top and rebuilt as three columns each; then no
// vertex of either wall has fewer than N edges through. (Parameters: N, and the edges
// through inside the patch.)
class CentroidSplitPatch : public ::testing::TestWithParam<std::pair<int, int>> {};

TEST_P(CentroidSplitPatch, ColumnsWithEveryBoundingSideFixedAreSplitAtTheirCentroids) {
  const auto [n, inside] = GetParam();
  const double t = 0.25, size = 8.0;
  const int cells = 8;
  Plate p{model::makeBox(Vec3(0, 0, 0), Vec3(size, size, t)), {}};
  auto [lo, hi] = gridWalls(cells, size, t);
  std::vector<int> levels;
  for (int j = 0; j <= cells; ++j)
    for (int i = 0; i <= cells; ++i)
      levels.push_back(i > 2 && i < 6 && j > 2 && j < 6 ? inside : n);  // 3 x 3 vertices inside
  p.mesh = test::steppedMesh(p.model, lo, hi, levels, test::gridTriangles(cells, cells), t / 10);
  ASSERT_TRUE(mesh::verify(p.mesh).ok()) << mesh::verify(p.mesh).summary();
  const double volume = totalVolume(p.mesh);
  StackOptions o;
  o.through = n;
  StackResult r = refineThroughThickness(p.mesh, p.model, searchFor(p, n), o);
  ASSERT_TRUE(mesh::verify(p.mesh).ok()) << mesh::verify(p.mesh).summary();
  EXPECT_EQ(r.waves, 0);
  EXPECT_GT(r.centroidSplits, 0);
  EXPECT_EQ(r.rebuiltColumns, r.candidateColumns);
  EXPECT_EQ(r.constrainedColumns + r.cyclicColumns + r.invalidColumns + r.notWedgeColumns, 0);
  EXPECT_NEAR(totalVolume(p.mesh), volume, 1e-9 * volume);
  expectNoDeficientOnWalls(p, n, t);
  expectPositiveTets(p.mesh);
  EXPECT_LT(maxDihedral(p.mesh), 150.0);
}

INSTANTIATE_TEST_SUITE_P(Columns, CentroidSplitPatch,
                         ::testing::Values(std::pair{4, 1}, std::pair{4, 2}, std::pair{4, 3},
                                           std::pair{3, 1}, std::pair{5, 1}));

// The other case: only the vertices of a patch in the middle of a one-element plate are
// refined. The tets round the patch stay, and their sides become fans once the paths are
// split, with an edge straight across the plate; a split at the centroids would leave the
// column as deficient as before with new vertices, so the columns are left as they are.
TEST(Columns, ColumnsFixedByFansAreNotSplitAtTheirCentroids) {
  Plate p = makePlate(8, 8.0, 0.25);
  OppositeSearch s = searchFor(p, 4);
  std::erase_if(s.vertices, [&](const OppositeVertex& ov) {
    const Vec3& x = p.mesh.point(ov.vertex);
    return x.x() < 2 - 1e-9 || x.x() > 6 + 1e-9 || x.y() < 2 - 1e-9 || x.y() > 6 + 1e-9;
  });
  const size_t tets = p.mesh.count(Topo::Tet);
  StackResult r = refineToFour(p, s);
  EXPECT_EQ(r.centroidSplits, 0);
  EXPECT_EQ(r.rebuiltColumns, 0);
  EXPECT_GT(r.constrainedColumns, 0);
  EXPECT_EQ(p.mesh.count(Topo::Tet), tets);  // nothing split: no column is rebuilt
}

// A column next to tets that stay (here: a wall the column method does not own) passes its
// fixed side on through the columns to a free boundary side (a wave); the mesh stays valid.
TEST(Columns, FixedSidesArePassedOnToTheBoundary) {
  Plate p = makePlate(4, 4.0, 0.25);
  // Refine only the vertices of the left half: the columns on its border face the right
  // half's tets, which stay.
  OppositeSearch s = searchFor(p, 4);
  OppositeSearch left = s;
  left.vertices.clear();
  for (const OppositeVertex& ov : s.vertices)
    if (p.mesh.point(ov.vertex).x() < 2.0 + 1e-9) left.vertices.push_back(ov);
  StackResult r = refineToFour(p, left);
  EXPECT_GT(r.waves, 0);
  EXPECT_EQ(r.rebuiltColumns, 16);
  expectPositiveTets(p.mesh);
}

}  // namespace
}  // namespace galm::thin

namespace galm::thin {
namespace {

// 12.2.4, the V configuration: a bottom edge of the plate is split, so that the top edge
// above it has opposite vertices with no edge between them, only the new vertex. The top
// edge is split above it; then every column has its opposite face and is rebuilt.
TEST(Columns, VConfigurationIsMatchedByASplitAbove) {
  Plate p = makePlate(4, 4.0, 0.25);
  const double t = 0.25;
  auto at = [&](const Vec3& x) { return vertexAt(p, x); };
  Entity a0 = at({1, 2, 0}), b0 = at({2, 2, 0});
  Entity bottomEdge = p.mesh.findEdge(a0, b0);
  ASSERT_TRUE(bottomEdge.valid());
  EntityId bottom = p.mesh.classification(bottomEdge);
  ASSERT_EQ(bottom.dim, 2);
  model::ClosestPoint mid = p.model.closestPointOnFace(bottom.tag, Vec3(1.5, 2, 0));
  ASSERT_TRUE(mesh::splitEdge(p.mesh, bottomEdge, mid.point, mid.param));
  OppositeSearch s = searchFor(p, 4);
  Entity a = at({1, 2, t}), b = at({2, 2, t});
  ASSERT_TRUE(p.mesh.findEdge(a, b).valid());
  // Before matching, the two columns on edge ab have no opposite face.
  StackOptions o;
  o.through = 4;
  const int splits = splitForOppositeEdges(p.mesh, p.model, s, 4);
  EXPECT_EQ(splits, 1);
  EXPECT_FALSE(p.mesh.findEdge(a, b).valid());
  Entity m = at({1.5, 2, t});
  ASSERT_TRUE(m.valid());
  StackResult r = refineThroughThickness(p.mesh, p.model, s, o);
  ASSERT_TRUE(mesh::verify(p.mesh).ok()) << mesh::verify(p.mesh).summary();
  EXPECT_EQ(r.rebuiltColumns, 34);  // 32, and the two halves of the split ones
  expectNoDeficientOnWalls(p, 4, t);
  EXPECT_LE(maxDihedral(p.mesh), 120.0);
}

}  // namespace
}  // namespace galm::thin

namespace galm::thin {
namespace {

// 12.2.2's master tetrahedron: the three vertices of one top triangle share one opposite
// vertex (and the triangles around it, two). Every column is rebuilt.
TEST(Columns, TetrahedralConfigurationWhereThreeVerticesShareTheirOpposite) {
  const double t = 0.25, size = 4.0;
  const int cells = 4;
  Plate p{model::makeBox(Vec3(0, 0, 0), Vec3(size, size, t)), {}};
  auto [lo, hi] = gridWalls(cells, size, t);
  std::vector<int> lowerOf(lo.size());
  std::iota(lowerOf.begin(), lowerOf.end(), 0);
  // The triangle (1,1) (2,1) (2,2) of the grid (its square has the diagonal a-c).
  const int a = 1 + 5 * 1, b = 2 + 5 * 1, c = 2 + 5 * 2;
  lo[a] = Vec3(5.0 / 3, 4.0 / 3, 0);
  lowerOf[b] = a;
  lowerOf[c] = a;
  auto tris = test::gridTriangles(cells, cells);
  ASSERT_NE(std::find(tris.begin(), tris.end(), std::array<int, 3>{a, b, c}), tris.end());
  p.mesh = test::extrudedMesh(p.model, lo, hi, tris, t / 10, lowerOf);
  ASSERT_TRUE(mesh::verify(p.mesh).ok()) << mesh::verify(p.mesh).summary();
  OppositeSearch s = searchFor(p, 4);
  StackOptions o;
  o.through = 4;
  StackResult r = refineThroughThickness(p.mesh, p.model, s, o);
  ASSERT_TRUE(mesh::verify(p.mesh).ok()) << mesh::verify(p.mesh).summary();
  EXPECT_EQ(r.rebuiltColumns, 32);
  expectNoDeficientOnWalls(p, 4, t);
  expectPositiveTets(p.mesh);
}

}  // namespace
}  // namespace galm::thin

namespace galm::thin {
namespace {

// 12.2.5, the star configuration: the diagonal of an inner lateral quad is split at its
// middle, so that a vertex between the walls is joined to the quad's four corners and the
// two columns on the quad are no stacks of wedges. Its centre is collapsed back onto a
// corner; then every column is rebuilt and nothing is left deficient.
TEST(Columns, StarConfigurationIsCollapsedBackToARegularQuad) {
  Plate p = makePlate(4, 4.0, 0.25);
  const double t = 0.25;
  auto at = [&](const Vec3& x) { return vertexAt(p, x); };
  Entity a0 = at({1, 2, 0}), b0 = at({2, 2, 0}), a1 = at({1, 2, t}), b1 = at({2, 2, t});
  Entity diagonal = p.mesh.findEdge(a0, b1);
  if (!diagonal.valid()) diagonal = p.mesh.findEdge(b0, a1);
  ASSERT_TRUE(diagonal.valid());
  ASSERT_EQ(p.mesh.classification(diagonal).dim, 3);
  std::optional<Entity> m =
      mesh::splitEdge(p.mesh, diagonal, Vec3(1.5, 2, t / 2), Vec2::Zero());
  ASSERT_TRUE(m);
  for (Entity corner : {a0, b0, a1, b1}) ASSERT_TRUE(p.mesh.findEdge(*m, corner).valid());
  ASSERT_TRUE(mesh::verify(p.mesh).ok()) << mesh::verify(p.mesh).summary();
  OppositeSearch s = searchFor(p, 4);
  // Without the collapse, the two columns on the quad are not stacks of wedges.
  {
    mesh::Mesh copy = p.mesh;
    StackOptions o;
    o.through = 4;
    StackResult r = refineThroughThickness(copy, p.model, s, o);
    EXPECT_GE(r.notWedgeColumns, 2);
    EXPECT_LT(r.rebuiltColumns, 32);
  }
  EXPECT_EQ(collapseStarVertices(p.mesh, s, 4), 1);
  EXPECT_FALSE(p.mesh.alive(*m));
  ASSERT_TRUE(mesh::verify(p.mesh).ok()) << mesh::verify(p.mesh).summary();
  s = searchFor(p, 4);
  StackOptions o;
  o.through = 4;
  StackResult r = refineThroughThickness(p.mesh, p.model, s, o);
  ASSERT_TRUE(mesh::verify(p.mesh).ok()) << mesh::verify(p.mesh).summary();
  EXPECT_EQ(r.rebuiltColumns, 32);
  EXPECT_EQ(r.notWedgeColumns, 0);
  expectNoDeficientOnWalls(p, 4, t);
  EXPECT_LE(maxDihedral(p.mesh), 120.0);
}

}  // namespace
}  // namespace galm::thin
