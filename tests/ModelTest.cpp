// Unit tests of the model layer on models built in code (model/Construct.h) and on bad
// input files written at test time.

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <set>
#include <sstream>

#include "common/Error.h"
#include "model/Construct.h"
#include "model/Model.h"
#include "ModelTestShapes.h"
#include "ScratchDir.h"

using namespace galm;
using namespace galm::model;

namespace {

std::string tempPath(const std::string& name) {
  const std::string dir = galm::testing::scratch().file("model_test_tmp");
  std::filesystem::create_directories(dir);
  return dir + "/" + name;
}

void writeFile(const std::string& path, const std::string& content) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out << content;
}

std::string readFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

Vec2 midUV(const Model& m, int face) {
  const ParamRange r = m.paramRange({2, face});
  return 0.5 * (r.lo + r.hi);
}

Vec3 faceCentre(const Model& m, int face) { return m.facePoint(face, midUV(m, face)); }

// Expects an Input error whose message names `path`.
void expectInputError(const std::string& path) {
  try {
    Model::load(path);
    FAIL() << "no error for " << path;
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::Input) << e.what();
    EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
    EXPECT_EQ(std::string(e.what()).find('\n'), std::string::npos) << "one line: " << e.what();
  }
}


}  // namespace

// ---- box --------------------------------------------------------------------------------

TEST(ModelBox, CountsAndAdjacency) {
  const Model m = makeBox({0, 0, 0}, {1, 2, 3});
  EXPECT_EQ(m.count(3), 1);
  EXPECT_EQ(m.count(2), 6);
  EXPECT_EQ(m.count(1), 12);
  EXPECT_EQ(m.count(0), 8);
  EXPECT_EQ(m.boundary({3, 0}).size(), 6u);
  for (int f = 0; f < 6; ++f) {
    EXPECT_EQ(m.boundary({2, f}).size(), 4u);
    EXPECT_EQ(m.upward({2, f}), std::vector<int>{0});
    EXPECT_TRUE(m.freeEdges(f).empty());
  }
  for (int e = 0; e < 12; ++e) {
    EXPECT_EQ(m.boundary({1, e}).size(), 2u);
    EXPECT_EQ(m.upward({1, e}).size(), 2u);
  }
  for (int v = 0; v < 8; ++v) EXPECT_EQ(m.upward({0, v}).size(), 3u);
  EXPECT_EQ(m.usesOfRegion(0).size(), 6u);
  EXPECT_NEAR(m.measure({3, 0}), 6.0, 1e-9);
  const Box b = m.boundingBox();
  EXPECT_NEAR(b.lo.x(), 0, 1e-6);
  EXPECT_NEAR(b.hi.z(), 3, 1e-6);
  EXPECT_NEAR(b.diagonal(), std::sqrt(14.0), 1e-5);
  // edge start/end vertices are the points at the ends of the parameter range
  for (int e = 0; e < 12; ++e) {
    const ParamRange r = m.paramRange({1, e});
    EXPECT_FALSE(r.periodic[0]);
    EXPECT_NEAR((m.edgePoint(e, r.lo.x()) - m.vertexPoint(m.boundary({1, e})[0])).norm(), 0, 1e-9);
    EXPECT_NEAR((m.edgePoint(e, r.hi.x()) - m.vertexPoint(m.boundary({1, e})[1])).norm(), 0, 1e-9);
  }
}

TEST(ModelBox, UsesAndNormals) {
  const Model m = makeBox({0, 0, 0}, {1, 2, 3});
  const Vec3 centre(0.5, 1, 1.5);
  for (int f = 0; f < 6; ++f) {
    EXPECT_EQ(m.faceType(f), FaceType::Boundary);
    const int inSide = m.regionOf({f, +1}) ? +1 : -1;
    EXPECT_EQ(m.regionOf({f, inSide}), std::optional<int>(0));
    EXPECT_FALSE(m.regionOf({f, -inSide}).has_value());
    const Vec2 uv = midUV(m, f);
    const Vec3 p = m.facePoint(f, uv);
    const Vec3 nIn = m.normal({f, inSide}, uv);
    EXPECT_NEAR(nIn.norm(), 1.0, 1e-12);
    EXPECT_GT(nIn.dot(centre - p), 0) << "use bounding the box points into it, face " << f;
    EXPECT_LT(m.normal({f, -inSide}, uv).dot(centre - p), 0);
    EXPECT_TRUE(m.faceContains(f, uv));
  }
  EXPECT_TRUE(m.regionContains(0, centre));
  EXPECT_FALSE(m.regionContains(0, Vec3(2, 2, 2)));
}

TEST(ModelBox, ClosestPointsRespectTrimming) {
  const Model m = makeBox({0, 0, 0}, {1, 1, 1});
  int bottom = -1;
  for (int f = 0; f < 6; ++f)
    if (std::abs(faceCentre(m, f).z()) < 1e-9) bottom = f;
  ASSERT_GE(bottom, 0);
  // inside the face: plain projection
  ClosestPoint c = m.closestPointOnFace(bottom, {0.3, 0.4, -2});
  EXPECT_NEAR((c.point - Vec3(0.3, 0.4, 0)).norm(), 0, 1e-9);
  EXPECT_NEAR(c.distance, 2, 1e-9);
  EXPECT_NEAR((m.facePoint(bottom, c.param) - c.point).norm(), 0, 1e-9);
  // outside the trimmed face: the closest point is on its boundary
  c = m.closestPointOnFace(bottom, {2, 0.5, -1});
  EXPECT_NEAR((c.point - Vec3(1, 0.5, 0)).norm(), 0, 1e-7);
  EXPECT_NEAR(c.distance, std::sqrt(2.0), 1e-7);
  EXPECT_NEAR((m.facePoint(bottom, c.param) - c.point).norm(), 0, 1e-7);
  EXPECT_FALSE(m.faceContains(bottom, c.param + Vec2(10, 10)));
  // with a guess
  c = m.closestPointOnFace(bottom, {0.6, 0.6, 0.5}, c.param);
  EXPECT_NEAR((c.point - Vec3(0.6, 0.6, 0)).norm(), 0, 1e-7);
  // edges: projection within and beyond the ends
  for (int e = 0; e < 12; ++e) {
    const Vec3 a = m.vertexPoint(m.boundary({1, e})[0]), b = m.vertexPoint(m.boundary({1, e})[1]);
    const Vec3 mid = 0.5 * (a + b);
    const Vec3 off = (b - a).unitOrthogonal();
    ClosestPoint ce = m.closestPointOnEdge(e, mid + 0.5 * off);
    EXPECT_NEAR((ce.point - mid).norm(), 0, 1e-9);
    EXPECT_NEAR(ce.distance, 0.5, 1e-9);
    ce = m.closestPointOnEdge(e, b + (b - a));
    EXPECT_NEAR((ce.point - b).norm(), 0, 1e-9);
    EXPECT_NEAR(m.edgeTangent(e, ce.param.x()).dot((b - a).normalized()), 1, 1e-9);
    EXPECT_NEAR(m.measure({1, e}), 1, 1e-9);
  }
  EXPECT_NEAR(m.measure({2, bottom}), 1, 1e-9);
}

// ---- two boxes sharing a face -------------------------------------------------------------

TEST(ModelTwoBoxes, InterfaceFace) {
  const Model m = makeTwoBoxes();
  ASSERT_EQ(m.count(3), 2);
  ASSERT_EQ(m.count(2), 11);
  EXPECT_EQ(m.count(1), 20);
  EXPECT_EQ(m.count(0), 12);
  int interfaces = 0, iface = -1;
  for (int f = 0; f < 11; ++f) {
    const FaceType t = m.faceType(f);
    if (t == FaceType::Interface) {
      ++interfaces;
      iface = f;
    } else {
      EXPECT_EQ(t, FaceType::Boundary);
    }
  }
  ASSERT_EQ(interfaces, 1);
  EXPECT_NEAR(faceCentre(m, iface).x(), 1.0, 1e-9);
  const auto a = m.regionOf({iface, -1}), b = m.regionOf({iface, +1});
  ASSERT_TRUE(a && b);
  EXPECT_NE(*a, *b);
  EXPECT_EQ(m.upward({2, iface}), (std::vector<int>{0, 1}));
  // the +1 normal points into the region bound by the +1 use
  const Vec2 uv = midUV(m, iface);
  const Vec3 p = m.facePoint(iface, uv);
  EXPECT_TRUE(m.regionContains(*b, p + 0.1 * m.normal({iface, +1}, uv)));
  EXPECT_TRUE(m.regionContains(*a, p + 0.1 * m.normal({iface, -1}, uv)));
  EXPECT_NEAR(m.measure({3, 0}), 1, 1e-9);
  EXPECT_NEAR(m.measure({3, 1}), 1, 1e-9);
  EXPECT_EQ(m.usesOfRegion(0).size() + m.usesOfRegion(1).size(), 12u);
}

TEST(ModelTwoBoxes, RadialOrder) {
  const Model m = makeTwoBoxes();
  int iface = -1;
  for (int f = 0; f < m.count(2); ++f)
    if (m.faceType(f) == FaceType::Interface) iface = f;
  ASSERT_GE(iface, 0);
  ASSERT_EQ(m.boundary({2, iface}).size(), 4u);
  for (int e : m.boundary({2, iface})) {
    const std::vector<RadialUse> radial = m.radialUses(e);
    ASSERT_EQ(radial.size(), 6u) << "edge " << e;
    std::set<int> faces;
    for (const RadialUse& r : radial) faces.insert(r.use.face);
    EXPECT_EQ(faces.size(), 3u);
    EXPECT_EQ(radial[0].angle, 0.0);
    for (size_t i = 0; i + 1 < radial.size(); ++i) EXPECT_LE(radial[i].angle, radial[i + 1].angle);
    // entries 2i, 2i+1 are the two uses of one face; 2i+1, 2i+2 (and last, first) bound one
    // wedge: the same region or none
    std::set<int> wedgeRegions;
    int emptyWedges = 0;
    for (size_t i = 0; i < radial.size(); i += 2) {
      EXPECT_EQ(radial[i].use.face, radial[i + 1].use.face);
      EXPECT_EQ(radial[i].use.side, -radial[i + 1].use.side);
      const RadialUse& x = radial[i + 1];
      const RadialUse& y = radial[(i + 2) % radial.size()];
      EXPECT_EQ(m.regionOf(x.use), m.regionOf(y.use)) << "edge " << e << " wedge " << i / 2;
      if (auto r = m.regionOf(x.use)) wedgeRegions.insert(*r); else ++emptyWedges;
    }
    EXPECT_EQ(wedgeRegions, (std::set<int>{0, 1}));
    EXPECT_EQ(emptyWedges, 1);
    // the two boxes' wedges are 90 degrees, the outside one 180
    std::vector<double> angles;
    for (size_t i = 0; i < radial.size(); i += 2) angles.push_back(radial[i].angle);
    std::vector<double> gaps = {angles[1] - angles[0], angles[2] - angles[1],
                                2 * std::numbers::pi - angles[2]};
    std::sort(gaps.begin(), gaps.end());
    EXPECT_NEAR(gaps[0], std::numbers::pi / 2, 1e-9);
    EXPECT_NEAR(gaps[1], std::numbers::pi / 2, 1e-9);
    EXPECT_NEAR(gaps[2], std::numbers::pi, 1e-9);
  }
}

// ---- embedded face ------------------------------------------------------------------------

TEST(ModelEmbedded, FaceInsideBox) {
  const Model m = makeBoxWithEmbeddedFace();
  ASSERT_EQ(m.count(3), 1);
  ASSERT_EQ(m.count(2), 7);
  int embedded = -1, nEmbedded = 0;
  for (int f = 0; f < m.count(2); ++f) {
    if (m.faceType(f) == FaceType::Embedded) {
      embedded = f;
      ++nEmbedded;
    } else {
      EXPECT_EQ(m.faceType(f), FaceType::Boundary);
    }
  }
  ASSERT_EQ(nEmbedded, 1);
  EXPECT_EQ(m.regionOf({embedded, +1}), std::optional<int>(0));
  EXPECT_EQ(m.regionOf({embedded, -1}), std::optional<int>(0));
  EXPECT_NEAR(faceCentre(m, embedded).x(), 0.5, 1e-9);
  EXPECT_NEAR(m.measure({2, embedded}), 0.25, 1e-9);
  const std::vector<int> free = m.freeEdges(embedded);
  EXPECT_EQ(free.size(), 4u);
  EXPECT_EQ(free, m.boundary({2, embedded}));
  for (int f = 0; f < m.count(2); ++f) {
    if (f != embedded) {
      EXPECT_TRUE(m.freeEdges(f).empty());
    }
  }
  EXPECT_NEAR(m.measure({3, 0}), 1, 1e-9);
  EXPECT_EQ(m.usesOfRegion(0).size(), 8u);
  // around a free edge: one face, its two uses, one wedge (all around) bounded by both
  const std::vector<RadialUse> radial = m.radialUses(free[0]);
  ASSERT_EQ(radial.size(), 2u);
  EXPECT_EQ(m.regionOf(radial[0].use), std::optional<int>(0));
  EXPECT_EQ(m.regionOf(radial[1].use), std::optional<int>(0));
}

// A loose face inside a solid becomes an embedded face of it, through the general fuse (the
// default) or, without it, through the classification of the face's point in the solid.
TEST(ModelEmbedded, LooseFaceInsideSolidFromFile) {
  const std::string path = tempPath("box_and_loose_square.brep");
  writeFile(path, kBoxAndLooseSquareBrep);
  for (bool conformal : {true, false}) {
    LoadOptions options;
    options.makeConformal = conformal;
    const Model m = Model::load(path, options);
    ASSERT_EQ(m.count(3), 1) << "conformal " << conformal;
    ASSERT_EQ(m.count(2), 7);
    int embedded = -1;
    for (int f = 0; f < 7; ++f)
      if (m.faceType(f) == FaceType::Embedded) embedded = f;
    ASSERT_GE(embedded, 0) << "conformal " << conformal;
    EXPECT_EQ(m.freeEdges(embedded).size(), 4u);
    EXPECT_EQ(m.upward({2, embedded}), std::vector<int>{0});
    EXPECT_EQ(m.usesOfRegion(0).size(), 8u);
    EXPECT_NEAR(m.measure({3, 0}), 1, 1e-9);
  }
}

// ---- cylinder -----------------------------------------------------------------------------

TEST(ModelCylinder, PeriodicCurvatureClosestPoint) {
  const double r = 2, h = 3;
  const Model m = makeCylinder(r, h);
  ASSERT_EQ(m.count(3), 1);
  ASSERT_EQ(m.count(2), 3);
  EXPECT_NEAR(m.measure({3, 0}), std::numbers::pi * r * r * h, 1e-6);
  int lateral = -1;
  for (int f = 0; f < 3; ++f)
    if (m.paramRange({2, f}).periodic[0]) lateral = f;
  ASSERT_GE(lateral, 0);
  const ParamRange range = m.paramRange({2, lateral});
  EXPECT_NEAR(range.period.x(), 2 * std::numbers::pi, 1e-12);
  EXPECT_NEAR(range.hi.x() - range.lo.x(), 2 * std::numbers::pi, 1e-9);
  EXPECT_TRUE(m.freeEdges(lateral).empty()) << "the seam is no free edge";
  const Vec2 uv = midUV(m, lateral);
  const Curvature k = m.curvature(lateral, uv);
  const double kBig = std::max(std::abs(k.kmin), std::abs(k.kmax));
  const double kSmall = std::min(std::abs(k.kmin), std::abs(k.kmax));
  EXPECT_NEAR(kBig, 1 / r, 1e-9);
  EXPECT_NEAR(kSmall, 0, 1e-9);
  // the use bounding the cylinder has its normal toward the axis; seen from that normal the
  // surface bends toward it (positive curvature around the circle)
  const int inSide = m.regionOf({lateral, +1}) ? +1 : -1;
  const Vec3 p = m.facePoint(lateral, uv);
  const Vec3 n = m.normal({lateral, inSide}, uv);
  EXPECT_GT(n.dot(Vec3(0, 0, p.z()) - p), 0);
  EXPECT_NEAR(std::hypot(p.x(), p.y()), r, 1e-9);
  // closest points: inside the lateral face, and beyond its top (on the top circle)
  ClosestPoint c = m.closestPointOnFace(lateral, {5, 0, 1});
  EXPECT_NEAR((c.point - Vec3(2, 0, 1)).norm(), 0, 1e-7);
  EXPECT_NEAR(c.distance, 3, 1e-7);
  EXPECT_TRUE(m.faceContains(lateral, c.param));
  c = m.closestPointOnFace(lateral, {0, 5, 10});
  EXPECT_NEAR((c.point - Vec3(0, 2, 3)).norm(), 0, 1e-6);
  EXPECT_NEAR(c.distance, std::sqrt(9.0 + 49.0), 1e-6);
  // a parameter one period away is still on the face
  EXPECT_TRUE(m.faceContains(lateral, uv + Vec2(2 * std::numbers::pi, 0)));
  // circle edges are periodic
  int circles = 0;
  for (int e = 0; e < m.count(1); ++e)
    if (m.paramRange({1, e}).periodic[0]) ++circles;
  EXPECT_EQ(circles, 2);
}

// ---- names and files ----------------------------------------------------------------------

TEST(ModelFiles, NamesRoundTripThroughStep) {
  Model m = makeTwoBoxes();
  int left = m.regionContains(0, {0.5, 0.5, 0.5}) ? 0 : 1;
  m.setName({3, left}, "left block");
  m.setName({3, 1 - left}, "right block");
  int inlet = -1;
  for (int f = 0; f < m.count(2); ++f)
    if (std::abs(faceCentre(m, f).x()) < 1e-9) inlet = f;
  ASSERT_GE(inlet, 0);
  m.setName({2, inlet}, "inlet");
  const std::string path = tempPath("two_boxes_named.step");
  writeStep(m, path);
  const Model back = Model::load(path);
  ASSERT_EQ(back.count(3), 2);
  ASSERT_EQ(back.count(2), 11);
  int interfaces = 0;
  for (int f = 0; f < back.count(2); ++f)
    if (back.faceType(f) == FaceType::Interface) ++interfaces;
  EXPECT_EQ(interfaces, 1) << "touching solids from STEP are made conformal again";
  for (int r = 0; r < 2; ++r)
    EXPECT_EQ(back.name({3, r}), back.regionContains(r, {0.5, 0.5, 0.5}) ? "left block" : "right block");
  int named = 0;
  for (int f = 0; f < back.count(2); ++f) {
    if (back.name({2, f}) == "inlet") {
      ++named;
      EXPECT_NEAR(faceCentre(back, f).x(), 0, 1e-6);
    }
  }
  EXPECT_EQ(named, 1);
  // BREP round trip keeps the conformal shape as it is
  const std::string brep = tempPath("two_boxes.brep");
  writeBrep(m, brep);
  const Model fromBrep = Model::load(brep);
  EXPECT_EQ(fromBrep.count(2), 11);
  EXPECT_EQ(fromBrep.count(3), 2);
}

TEST(ModelFiles, SampleBracketAndCentroids) {
  const Model m = Model::load(std::string(GALM_SAMPLES_DIR) + "/bracket.step");
  ASSERT_GE(m.count(3), 1);
  for (int r = 0; r < m.count(3); ++r) {
    EXPECT_GT(m.measure({3, r}), 0);
    const Box b = m.boundingBox({3, r});
    const Vec3 c = m.centroid({3, r});
    EXPECT_TRUE((c.array() >= b.lo.array() - 1e-9).all() && (c.array() <= b.hi.array() + 1e-9).all());
  }
  for (int f = 0; f < m.count(2); ++f) {
    EXPECT_NE(m.faceType(f), FaceType::Free);
    EXPECT_GT(m.measure({2, f}), 0);
  }
  const Model box = makeBox({0, 0, 0}, {2, 2, 2});
  EXPECT_NEAR((box.centroid({3, 0}) - Vec3(1, 1, 1)).norm(), 0, 1e-9);
  for (int f = 0; f < 6; ++f)
    EXPECT_NEAR((box.centroid({2, f}) - faceCentre(box, f)).norm(), 0, 1e-9);
}

TEST(ModelFiles, NumberingIsStable) {
  const std::string path = tempPath("box_stable.step");
  writeStep(makeCylinder(1, 2), path);
  const Model a = Model::load(path), b = Model::load(path);
  for (int d = 0; d < 4; ++d) ASSERT_EQ(a.count(d), b.count(d));
  for (int f = 0; f < a.count(2); ++f)
    EXPECT_NEAR((faceCentre(a, f) - faceCentre(b, f)).norm(), 0, 1e-12);
  EXPECT_NE(a.nativeShape(), nullptr);
}

TEST(ModelBadInput, MissingFile) { expectInputError(tempPath("does_not_exist.step")); }

TEST(ModelBadInput, EmptyFile) {
  const std::string path = tempPath("empty.step");
  writeFile(path, "");
  expectInputError(path);
}

TEST(ModelBadInput, TruncatedStep) {
  const std::string full = tempPath("box_full.step");
  writeStep(makeBox({0, 0, 0}, {1, 1, 1}), full);
  const std::string text = readFile(full);
  ASSERT_GT(text.size(), 1000u);
  const std::string path = tempPath("box_truncated.step");
  writeFile(path, text.substr(0, text.size() / 2));
  expectInputError(path);
}

TEST(ModelBadInput, GarbageStep) {
  std::string garbage;
  for (int i = 0; i < 4096; ++i) garbage.push_back(char((i * 7919 + 13) % 251));
  const std::string path = tempPath("garbage.step");
  writeFile(path, garbage);
  expectInputError(path);
}

TEST(ModelBadInput, GarbageIgesAndBrep) {
  const std::string iges = tempPath("garbage.igs");
  writeFile(iges, "this is not an IGES file\n");
  expectInputError(iges);
  const std::string brep = tempPath("garbage.brep");
  writeFile(brep, "this is not a BREP file\n");
  expectInputError(brep);
}

TEST(ModelBadInput, UnknownExtension) {
  const std::string path = tempPath("model.xyz");
  writeFile(path, "solid\n");
  expectInputError(path);
}

TEST(ModelBadInput, OpenShellHasNoVolume) {
  const std::string path = tempPath("square_face.brep");
  writeFile(path, kSquareFaceBrep);
  expectInputError(path);
  try {
    Model::load(path);
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("no closed volume"), std::string::npos) << e.what();
  }
}

TEST(ModelBadInput, ExtensionIsCaseInsensitive) {
  const std::string path = tempPath("BOX_UPPER.STEP");
  writeStep(makeBox({0, 0, 0}, {1, 1, 1}), path);
  EXPECT_EQ(Model::load(path).count(3), 1);
}
