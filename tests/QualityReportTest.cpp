#include <gtest/gtest.h>

#include <cmath>
#include <nlohmann/json.hpp>
#include <vector>

#include "common/Predicates.h"
#include "io/QualityReport.h"
#include "mesh/Mesh.h"

using namespace galm;
using mesh::Entity;
using mesh::Topo;

namespace {

// acos(1/3): every dihedral angle of the regular tet.
const double kRegularDihedral = std::acos(1.0 / 3.0) * 180.0 / M_PI;

std::vector<Entity> addVertices(mesh::Mesh& m, const std::vector<Vec3>& points, int region = 0) {
  std::vector<Entity> v;
  for (const Vec3& p : points) v.push_back(m.createVertex(p, EntityId{3, region}));
  return v;
}

Entity addTet(mesh::Mesh& m, Entity a, Entity b, Entity c, Entity d, int region = 0) {
  const Entity v[4] = {a, b, c, d};
  return m.buildEntity(Topo::Tet, EntityId{3, region}, v);
}

// Regular tet with edge 2*sqrt(2), positively oriented (det = +16).
mesh::Mesh regularTet() {
  mesh::Mesh m;
  auto v = addVertices(m, {{1, 1, 1}, {-1, 1, -1}, {1, -1, -1}, {-1, -1, 1}});
  addTet(m, v[0], v[1], v[2], v[3]);
  return m;
}

// Two tets sharing the face (b, c, d): the unit corner tet in region 0 (volume 1/6) and the
// tet towards (1,1,1) in region 1 (volume 1/3). Boundary triangles of the first go on
// face 0, those of the second on face 1, unless `leaveOneUnclassified`.
struct TwoTets {
  mesh::Mesh m;
  std::vector<Entity> v;
};

TwoTets twoTets(bool leaveOneUnclassified = false) {
  TwoTets t;
  t.v = addVertices(t.m, {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}, {1, 1, 1}});
  const auto& v = t.v;
  addTet(t.m, v[0], v[1], v[2], v[3], 0);
  addTet(t.m, v[1], v[2], v[3], v[4], 1);
  const int faces[6][4] = {{0, 1, 2, 0}, {0, 1, 3, 0}, {0, 2, 3, 0},
                           {1, 2, 4, 1}, {1, 3, 4, 1}, {2, 3, 4, 1}};
  for (int i = 0; i < 6; ++i) {
    if (leaveOneUnclassified && i == 5) continue;
    const Entity tri[3] = {v[faces[i][0]], v[faces[i][1]], v[faces[i][2]]};
    const Entity f = t.m.findEntity(Topo::Triangle, tri);
    EXPECT_TRUE(f.valid());
    t.m.reclassify(f, EntityId{2, faces[i][3]});
  }
  return t;
}

}  // namespace

TEST(QualityReport, RegularTetMeasures) {
  const mesh::Mesh m = regularTet();
  const io::QualityReport r = io::computeQualityReport(m);
  EXPECT_EQ(r.counts.at("tet"), 1);
  EXPECT_EQ(r.counts.at("triangle"), 4);
  EXPECT_EQ(r.counts.at("edge"), 6);
  EXPECT_EQ(r.counts.at("vertex"), 4);
  EXPECT_EQ(r.counts.at("prism"), 0);
  EXPECT_EQ(r.inverted, 0);
  EXPECT_EQ(r.degenerate, 0);
  EXPECT_NEAR(r.minDihedralDeg, 70.5288, 1e-4);
  EXPECT_NEAR(r.minDihedralDeg, kRegularDihedral, 1e-9);
  EXPECT_NEAR(r.maxDihedralDeg, kRegularDihedral, 1e-9);
  for (int i = 0; i < 18; ++i) EXPECT_EQ(r.dihedralHistogram[i], i == 7 ? 6 : 0) << "bin " << i;
  EXPECT_NEAR(r.minAspectRatio, 1.0, 1e-12);
  EXPECT_NEAR(r.meanAspectRatio, 1.0, 1e-12);
  EXPECT_NEAR(r.maxAspectRatio, 1.0, 1e-12);
  EXPECT_NEAR(r.minQuality, 1.0, 1e-12);
  ASSERT_EQ(r.regionTets.size(), 1u);
  EXPECT_EQ(r.regionTets.at(0), 1);
  EXPECT_NEAR(r.regionVolume.at(0), 8.0 / 3.0, 1e-12);
  // A lone tet whose triangles are classified on its region: all four are boundary
  // triangles that no model face holds.
  EXPECT_TRUE(r.faceTriangles.empty());
  EXPECT_EQ(r.unclassifiedBoundaryTriangles, 4);
}

TEST(QualityReport, NegativeTetIsInverted) {
  mesh::Mesh m;
  auto v = addVertices(m, {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}});
  ASSERT_LT(orient3d(m.point(v[0]), m.point(v[2]), m.point(v[1]), m.point(v[3])), 0);
  addTet(m, v[0], v[2], v[1], v[3]);
  const io::QualityReport r = io::computeQualityReport(m);
  EXPECT_EQ(r.inverted, 1);
  EXPECT_EQ(r.degenerate, 0);  // inverted is not also counted as degenerate
  EXPECT_LT(r.minQuality, 0.0);
  EXPECT_NEAR(r.regionVolume.at(0), -1.0 / 6.0, 1e-15);
}

TEST(QualityReport, FlatTetIsInvertedNotDegenerate) {
  mesh::Mesh m;
  auto v = addVertices(m, {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0.25, 0.25, 0}});
  addTet(m, v[0], v[1], v[2], v[3]);
  const io::QualityReport r = io::computeQualityReport(m);
  EXPECT_EQ(r.inverted, 1);  // orient3d == 0 counts as inverted
  EXPECT_EQ(r.degenerate, 0);
  EXPECT_EQ(r.minQuality, 0.0);
  EXPECT_TRUE(std::isinf(r.maxAspectRatio));
}

TEST(QualityReport, SliverIsDegenerate) {
  mesh::Mesh m;
  // Positive by the exact predicate, but with a mean ratio of about 1e-8.
  auto v = addVertices(m, {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0.5, 0.5, 1e-12}});
  addTet(m, v[0], v[1], v[2], v[3]);
  io::QualityReport r = io::computeQualityReport(m);
  EXPECT_EQ(r.inverted, 0);
  EXPECT_EQ(r.degenerate, 1);
  EXPECT_GT(r.minQuality, 0.0);
  EXPECT_LT(r.minQuality, 1e-6);
  // The threshold is an option: below it nothing is degenerate.
  r = io::computeQualityReport(m, io::QualityOptions{.degenerateQuality = 1e-12});
  EXPECT_EQ(r.degenerate, 0);
}

TEST(QualityReport, RegionVolumesAndFaces) {
  TwoTets t = twoTets();
  const io::QualityReport r = io::computeQualityReport(t.m);
  const auto& m = t.m;
  const auto& v = t.v;
  EXPECT_EQ(r.counts.at("tet"), 2);
  EXPECT_EQ(r.counts.at("triangle"), 7);
  EXPECT_EQ(r.counts.at("edge"), 9);
  EXPECT_EQ(r.counts.at("vertex"), 5);
  EXPECT_EQ(r.inverted, 0);
  ASSERT_EQ(r.regionVolume.size(), 2u);
  // One tet per region: the sum is that tet's volume exactly.
  EXPECT_EQ(r.regionVolume.at(0), tetVolume(m.point(v[0]), m.point(v[1]), m.point(v[2]), m.point(v[3])));
  EXPECT_EQ(r.regionVolume.at(1), tetVolume(m.point(v[1]), m.point(v[2]), m.point(v[3]), m.point(v[4])));
  EXPECT_DOUBLE_EQ(r.regionVolume.at(0), 1.0 / 6.0);
  EXPECT_DOUBLE_EQ(r.regionVolume.at(1), 1.0 / 3.0);
  EXPECT_EQ(r.regionTets.at(0), 1);
  EXPECT_EQ(r.regionTets.at(1), 1);
  ASSERT_EQ(r.faceTriangles.size(), 2u);
  EXPECT_EQ(r.faceTriangles.at(0), 3);
  EXPECT_EQ(r.faceTriangles.at(1), 3);
  // The shared triangle has two tets; every boundary triangle is on a face.
  EXPECT_EQ(r.unclassifiedBoundaryTriangles, 0);
  // Histogram holds all 12 angles.
  int angles = 0;
  for (int n : r.dihedralHistogram) angles += n;
  EXPECT_EQ(angles, 12);
  // The corner tet has three right angles (90, on the bin 8/9 edge up to rounding) and
  // three of acos(1/sqrt(3)) = 54.7 degrees; the second tet is regular (six in bin 7).
  EXPECT_EQ(r.dihedralHistogram[5], 3);
  EXPECT_EQ(r.dihedralHistogram[7], 6);
  EXPECT_EQ(r.dihedralHistogram[8] + r.dihedralHistogram[9], 3);
  EXPECT_NEAR(r.minDihedralDeg, std::acos(1.0 / std::sqrt(3.0)) * 180.0 / M_PI, 1e-9);
  EXPECT_NEAR(r.maxDihedralDeg, 90.0, 1e-9);
}

TEST(QualityReport, UnclassifiedBoundaryTriangleIsCounted) {
  TwoTets t = twoTets(/*leaveOneUnclassified=*/true);
  const io::QualityReport r = io::computeQualityReport(t.m);
  EXPECT_EQ(r.unclassifiedBoundaryTriangles, 1);
  EXPECT_EQ(r.faceTriangles.at(1), 2);
}

TEST(QualityReport, SurfaceMeshHasNoUnclassifiedBoundary) {
  // Without regions there is no volume boundary to check.
  mesh::Mesh m;
  std::vector<Entity> v;
  for (Vec3 p : {Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0, 1, 0)}) v.push_back(m.createVertex(p, EntityId{2, 4}));
  m.buildEntity(Topo::Triangle, EntityId{2, 4}, v);
  const io::QualityReport r = io::computeQualityReport(m);
  EXPECT_EQ(r.unclassifiedBoundaryTriangles, 0);
  EXPECT_EQ(r.faceTriangles.at(4), 1);
  EXPECT_EQ(r.counts.at("tet"), 0);
}

TEST(QualityReport, EmptyMesh) {
  const mesh::Mesh m;
  const io::QualityReport r = io::computeQualityReport(m);
  for (const auto& [name, n] : r.counts) EXPECT_EQ(n, 0) << name;
  EXPECT_EQ(r.counts.size(), 7u);
  EXPECT_EQ(r.inverted, 0);
  EXPECT_EQ(r.minDihedralDeg, 0.0);
  EXPECT_EQ(r.maxDihedralDeg, 0.0);
  EXPECT_EQ(r.meanAspectRatio, 0.0);
  EXPECT_EQ(r.minQuality, 0.0);
  EXPECT_TRUE(r.regionVolume.empty());
  EXPECT_EQ(r.unclassifiedBoundaryTriangles, 0);
  const auto j = nlohmann::json::parse(io::toJson(r));
  EXPECT_EQ(j["inverted"], 0);
  EXPECT_TRUE(j["regions"].empty());
  EXPECT_FALSE(io::toText(r).empty());
}

TEST(QualityReport, PrismAndPyramidInversion) {
  mesh::Mesh m;
  // Positive prism: (0,1,2) counter-clockwise seen from above, (3,4,5) on top.
  auto p = addVertices(m, {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}, {1, 0, 1}, {0, 1, 1}});
  m.buildEntity(Topo::Prism, EntityId{3, 0}, p);
  io::QualityReport r = io::computeQualityReport(m);
  EXPECT_EQ(r.counts.at("prism"), 1);
  EXPECT_EQ(r.inverted, 0);

  // The same prism upside down (top listed first) is inverted.
  mesh::Mesh flipped;
  auto q = addVertices(flipped, {{0, 0, 1}, {1, 0, 1}, {0, 1, 1}, {0, 0, 0}, {1, 0, 0}, {0, 1, 0}});
  flipped.buildEntity(Topo::Prism, EntityId{3, 0}, q);
  EXPECT_EQ(io::computeQualityReport(flipped).inverted, 1);

  // Pyramid: base (0,1,2,3) counter-clockwise seen from the apex.
  mesh::Mesh pyr;
  auto y = addVertices(pyr, {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}, {0.5, 0.5, 1}});
  pyr.buildEntity(Topo::Pyramid, EntityId{3, 0}, y);
  r = io::computeQualityReport(pyr);
  EXPECT_EQ(r.counts.at("pyramid"), 1);
  EXPECT_EQ(r.inverted, 0);
  mesh::Mesh pyrDown;
  auto z = addVertices(pyrDown, {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}, {0.5, 0.5, -1}});
  pyrDown.buildEntity(Topo::Pyramid, EntityId{3, 0}, z);
  EXPECT_EQ(io::computeQualityReport(pyrDown).inverted, 1);
}

TEST(QualityReport, JsonRoundTrip) {
  TwoTets t = twoTets();
  const io::QualityReport r = io::computeQualityReport(t.m);
  const std::string text = io::toJson(r);
  const auto j = nlohmann::json::parse(text);
  // Key order is part of the format (diffs of golden statistics).
  const std::vector<std::string> keys = {"counts", "inverted", "degenerate", "dihedral",
                                         "aspect_ratio", "min_quality", "regions", "faces",
                                         "unclassified_boundary_triangles"};
  size_t last = 0;
  for (const auto& k : keys) {
    ASSERT_TRUE(j.contains(k)) << k;
    const size_t at = text.find("\"" + k + "\"");
    EXPECT_GT(at, last) << k;
    last = at;
  }
  EXPECT_EQ(j["counts"]["tet"], 2);
  EXPECT_EQ(j["counts"]["triangle"], 7);
  EXPECT_EQ(j["inverted"], 0);
  EXPECT_EQ(j["degenerate"], 0);
  ASSERT_EQ(j["dihedral"]["histogram"].size(), 18u);
  EXPECT_EQ(j["dihedral"]["min"].get<double>(), r.minDihedralDeg);
  EXPECT_EQ(j["dihedral"]["max"].get<double>(), r.maxDihedralDeg);
  EXPECT_EQ(j["aspect_ratio"]["mean"].get<double>(), r.meanAspectRatio);
  EXPECT_EQ(j["min_quality"].get<double>(), r.minQuality);
  ASSERT_EQ(j["regions"].size(), 2u);
  EXPECT_EQ(j["regions"][0]["region"], 0);
  EXPECT_EQ(j["regions"][0]["tets"], 1);
  EXPECT_EQ(j["regions"][0]["volume"].get<double>(), r.regionVolume.at(0));
  EXPECT_DOUBLE_EQ(j["regions"][1]["volume"].get<double>(), 1.0 / 3.0);
  ASSERT_EQ(j["faces"].size(), 2u);
  EXPECT_EQ(j["faces"][1]["face"], 1);
  EXPECT_EQ(j["faces"][1]["triangles"], 3);
  EXPECT_EQ(j["unclassified_boundary_triangles"], 0);
}

TEST(QualityReport, JsonWritesInfiniteAsNull) {
  mesh::Mesh m;
  auto v = addVertices(m, {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0.25, 0.25, 0}});
  addTet(m, v[0], v[1], v[2], v[3]);
  const auto j = nlohmann::json::parse(io::toJson(io::computeQualityReport(m)));
  EXPECT_TRUE(j["aspect_ratio"]["max"].is_null());
}

TEST(QualityReport, TextHasAlignedRowsAndBars) {
  const io::QualityReport r = io::computeQualityReport(regularTet());
  const std::string text = io::toText(r);
  EXPECT_NE(text.find("inverted elements"), std::string::npos);
  EXPECT_NE(text.find("tet"), std::string::npos);
  EXPECT_NE(text.find("R0"), std::string::npos);
  // The 70-80 bin holds all six angles: the full-width bar; the others are empty.
  const size_t row = text.find(" 70- 80");
  ASSERT_NE(row, std::string::npos);
  const std::string line = text.substr(row, text.find('\n', row) - row);
  EXPECT_NE(line.find(std::string(50, '#')), std::string::npos) << line;
  const size_t other = text.find(" 60- 70");
  ASSERT_NE(other, std::string::npos);
  EXPECT_EQ(text.substr(other, text.find('\n', other) - other).find('#'), std::string::npos);
  // Values start in the same column on every labelled row.
  const size_t a = text.find("inverted elements");
  const size_t b = text.find("degenerate elements");
  const size_t lineA = text.rfind('\n', a) + 1, lineB = text.rfind('\n', b) + 1;
  EXPECT_EQ(text.find_first_of("0123456789", a) - lineA, text.find_first_of("0123456789", b) - lineB);
}
