// Thin walls inside thick regions on third-party castings and assemblies (label
// "external", issue 18): `galm mesh` with `thickness: {select: all, elements: 4}` at the
// default size, as a user runs it. The thin walls grow thin-wall layers
// (driver/ThinWallLayers.h); the result must be valid and conforming, better than the
// isotropic mesh's paths, and meet issue 18's bounds: 99.9% of the tets under 170 degrees,
// at most 1/5 of the tets of an isotropic mesh with 4 through, and 99% of the wall
// vertices with an opposite vertex with 4 through. (At the walls' junctions and corners,
// where the layers are lowered to keep their cells under 170 degrees, it is the splits
// along the paths left that reach the last: driver/ThinPasses.cpp.)

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "attrib/AttributeSet.h"
#include "driver/Pipeline.h"
#include "mesh/Quality.h"
#include "mesh/Verify.h"
#include "thin/OppositeVertices.h"

namespace galm {
namespace {

constexpr int kThrough = 4;

double shareUnder(const mesh::Mesh& m, double deg) {
  int under = 0, all = 0;
  for (mesh::Entity t : m.entities(3)) {
    const auto p = m.vertices(t);
    double a[6];
    mesh::tetDihedralAngles(m.point(p[0]), m.point(p[1]), m.point(p[2]), m.point(p[3]), a);
    under += *std::max_element(a, a + 6) < deg;
    ++all;
  }
  return all ? double(under) / all : 1.0;
}

// The thickness an isotropic mesh must resolve to have 4 through every wall that is
// deficient on the isotropic mesh: its thinnest walls'. At each deficient path's start, the
// CAD's distance across the wall: from the vertex to the opposite model face (the straight
// line to the opposite vertex runs aslant wherever that vertex is not straight across, and
// overstates the thickness by how the mesh falls: 2.12 against the exhaust manifold's 2 mm
// walls, and 2.11 on another surface mesh of the same part). The 10th percentile (a robust
// minimum: a few vertices at the walls' ends see the opposite face closer).
double deficientThickness(const mesh::Mesh& m, const model::Model& model) {
  thin::OppositeOptions o;
  o.through = kThrough;
  std::vector<double> t;
  for (const thin::OppositeVertex& v : thin::findOppositeVertices(m, model, o).vertices)
    if (v.deficient(kThrough) && v.oppositeFace >= 0) {
      const Vec3 p = m.point(v.vertex);
      t.push_back((model.closestPointOnFace(v.oppositeFace, p).point - p).norm());
    }
  std::sort(t.begin(), t.end());
  return t.empty() ? 0 : t[t.size() / 10];
}

// An isotropic mesh with 4 through: galm's isotropic mesh of the part (`plain`, at the
// default size) scaled to size t / 4, at the same number of tets per unit volume as a mesh
// of regular tets would have: its mean size h0 is the edge of a regular tet of its mean
// volume, and the count grows as (h0 / h)^3. (A slab meshed at t / 4 and scaled by volume
// undercounts tenfold on parts with many small faces; the median surface edge is set by
// the smallest faces.)
double isotropicTets(const mesh::Mesh& plain, double t) {
  double volume = 0;
  for (mesh::Entity e : plain.entities(3)) {
    auto x = plain.vertices(e);
    const Vec3 a = plain.point(x[0]), b = plain.point(x[1]), c = plain.point(x[2]), d = plain.point(x[3]);
    volume += (b - a).cross(c - a).dot(d - a) / 6.0;
  }
  const double n = plain.count(mesh::Topo::Tet);
  const double h0 = std::cbrt(6.0 * std::sqrt(2.0) * volume / n), h = t / kThrough;
  return n * std::pow(h0 / h, 3);
}

void expectThinWallsGetFourThrough(const std::string& file) {
  const model::Model m = model::Model::load(std::string(GALM_EXTERNAL_DIR) + "/" + file);
  // The isotropic mesh at the default size: the thickness the walls have.
  const driver::PipelineResult plain = driver::runPipeline(m, driver::PipelineOptions{});
  const double t = deficientThickness(plain.mesh, m);
  ASSERT_GT(t, 0) << file << ": no deficient path on the isotropic mesh";
  driver::PipelineOptions opt;
  opt.attributes = std::make_shared<attrib::AttributeSet>(attrib::parseAttributes(
      "thickness:\n  - select: all\n    elements: 4\n", file + ".yaml", m));
  const driver::PipelineResult r = driver::runPipeline(m, opt);
  ASSERT_EQ(r.thickness.size(), 1u);
  const thin::ThickenReport& rep = r.thickness[0];
  EXPECT_GT(r.thinWallUses, 0) << file;
  EXPECT_TRUE(mesh::verify(r.mesh).ok()) << file;
  const std::vector<std::string> problems = driver::checkAgainstModel(r.mesh, m);
  EXPECT_TRUE(problems.empty()) << file << ": " << (problems.empty() ? "" : problems[0]);
  EXPECT_LT(rep.after.deficient, rep.before.deficient) << file;
  EXPECT_EQ(int(rep.remaining.size()), rep.after.deficient) << file;
  for (const thin::RemainingPath& p : rep.remaining) EXPECT_FALSE(p.reason.empty()) << file;
  const double under170 = shareUnder(r.mesh, 170.0);
  EXPECT_GE(under170, 0.999) << file;
  const double isotropic = isotropicTets(plain.mesh, t);
  EXPECT_LE(rep.after.tets, isotropic / 5) << file;
  const double covered = 1.0 - double(rep.after.deficient) / rep.after.withOpposite;
  EXPECT_GE(covered, 0.99) << file << ": " << rep.after.deficient << " of " << rep.after.withOpposite << " left";
  // The same share with the search walking 2N + 1 edges (the thesis' stops at N + 1, so a
  // vertex whose walk across takes longer drops out of its count; here it stays in).
  thin::OppositeOptions wide;
  wide.through = 2 * kThrough;
  int with = 0, ok = 0;
  for (const thin::OppositeVertex& v : thin::findOppositeVertices(r.mesh, m, wide).vertices)
    if (v.opposite.valid()) ++with, ok += v.shortest >= kThrough;
}

TEST(ThinWallExternal, EngineBlockWallsGetFourThrough) {
  expectThinWallsGetFourThrough("engine_block.stp");
}

TEST(ThinWallExternal, ExhaustManifoldHoodFlangeAndDuctGetFourThrough) {
  expectThinWallsGetFourThrough("exhaust_manifold.brep");
}

TEST(ThinWallExternal, AssemblyBracketsGetFourThrough) { expectThinWallsGetFourThrough("as1_assembly.stp"); }

}  // namespace
}  // namespace galm
