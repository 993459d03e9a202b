// Scale invariance (issue 22, item 6): a model at another scale (model/Scaled.h) keeps its
// numbering, names and measures; a bad factor is a clear error; the normalising factor is a
// power of two; and the pipeline meshes a part at 2^-10 and 2^10 of its size alike.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <functional>
#include <initializer_list>
#include <limits>
#include <memory>
#include <string>

#include "attrib/AttributeSet.h"
#include "common/Error.h"
#include "common/Normalise.h"
#include "driver/Pipeline.h"
#include "mesh/Quality.h"
#include "model/Construct.h"
#include "model/Scaled.h"

using namespace galm;

namespace {

constexpr double kScales[] = {1.0 / 1024, 1024.0};

model::Model bracket() { return model::Model::load(std::string(GALM_SAMPLES_DIR) + "/bracket.step"); }

}  // namespace

TEST(ScaleInvariance, ScaledModelKeepsNumberingNamesAndMeasures) {
  model::Model m = bracket();
  for (double s : kScales) {
    model::Model k = model::scaledModel(m, s);
    for (int d = 0; d < 4; ++d) ASSERT_EQ(k.count(d), m.count(d));
    for (int d = 1; d < 4; ++d)
      for (int t = 0; t < m.count(d); ++t) {
        const double expect = m.measure(EntityId{d, t}) * std::pow(s, d);
        EXPECT_NEAR(k.measure(EntityId{d, t}), expect, 1e-9 * expect) << toString(EntityId{d, t});
        EXPECT_EQ(k.name(EntityId{d, t}), m.name(EntityId{d, t}));
      }
    for (int v = 0; v < m.count(0); ++v)
      EXPECT_LE((k.vertexPoint(v) - s * m.vertexPoint(v)).norm(), 1e-12 * s * m.boundingBox().diagonal());
  }
}

TEST(ScaleInvariance, NormalisingFactorIsThePowerOfTwoIntoTheNormalisedRange) {
  const double hi = std::ldexp(1.0, kNormalisedDiagonalExponent), lo = hi / 2;
  for (double d : {1e-9, 0.3, 0.5, 0.99, 1.0, 7.0, 64.0, 127.9, 1e3, 4096.0, 1e12}) {
    const double f = normalisingFactor(d);
    int e = 0;
    EXPECT_EQ(std::frexp(f, &e), 0.5) << d;  // a power of two
    EXPECT_GE(d * f, lo) << d;
    EXPECT_LT(d * f, hi) << d;
    EXPECT_EQ(normalisingFactor(d * 1024), f / 1024) << d;
  }
  EXPECT_EQ(normalisingFactor(0.0), 1.0);
  EXPECT_EQ(normalisingFactor(std::numeric_limits<double>::infinity()), 1.0);
}

TEST(ScaleInvariance, ScaledModelRejectsABadFactor) {
  model::Model m = bracket();
  for (double s : {0.0, -1.0, std::numeric_limits<double>::infinity()}) {
    try {
      model::scaledModel(m, s);
      ADD_FAILURE() << "factor " << s << " accepted";
    } catch (const Error& e) {
      EXPECT_EQ(e.kind(), ErrorKind::Input);
    }
  }
}

// ---------------------------------------------------------------------------------------
// The whole pipeline at 2^-10 and 2^10 of a part's size, every length of the request scaled
// alike, against the part at its own size. Powers of two scale exactly in floating point,
// so any difference comes from an absolute constant somewhere in galm or in what it calls:
// the mesh must be the same up to the scale, entity for entity.

namespace {

std::string num(double v) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}

// One case: the model file, and its attribute text with every length scaled by s.
struct Case {
  std::string file;  // in samples/, or a name of a model built in code (see load)
  std::function<std::string(double s)> attributes;  // empty text: no attribute file
  std::function<void(const driver::PipelineResult&)> expectDone;  // what the request asks
  std::function<model::Model()> build{};  // set: the model built in code
  model::Model load() const {
    return build ? build() : model::Model::load(std::string(GALM_SAMPLES_DIR) + "/" + file);
  }
};

driver::PipelineResult meshAt(const model::Model& unit, const Case& c, double s) {
  model::Model m = model::scaledModel(unit, s);
  driver::PipelineOptions opt;
  opt.surface.scaleInvariant = opt.volume.scaleInvariant = true;
  const std::string text = c.attributes(s);
  if (!text.empty())
    opt.attributes = std::make_shared<attrib::AttributeSet>(attrib::parseAttributes(text, "scaled.yaml", m));
  return driver::runPipeline(m, opt);
}

// Same counts, classifications, points (scaled) and every dihedral angle of every tet.
void expectSameUpToScale(const mesh::Mesh& a, const mesh::Mesh& b, double s, double diag) {
  for (mesh::Topo t : {mesh::Topo::Vertex, mesh::Topo::Edge, mesh::Topo::Triangle, mesh::Topo::Tet})
    ASSERT_EQ(b.count(t), a.count(t)) << "topology " << int(t) << " at scale " << s;
  const auto va = a.entities(0), vb = b.entities(0);
  int moved = 0;
  for (size_t i = 0; i < va.size(); ++i) {
    ASSERT_EQ(b.classification(vb[i]), a.classification(va[i])) << "vertex " << i;
    // Round-off of the scaled CAD (OCCT scales coefficients, not always exactly: the
    // closest-point projections run on the scaled surfaces) stays far below this.
    if ((b.point(vb[i]) - s * a.point(va[i])).norm() > 1e-9 * s * diag) ++moved;
  }
  EXPECT_EQ(moved, 0) << "vertices not at the scaled points, at scale " << s;
  const auto ta = a.entities(3), tb = b.entities(3);
  double worst = 0;
  for (size_t i = 0; i < ta.size(); ++i) {
    auto p = a.vertices(ta[i]), q = b.vertices(tb[i]);
    double da[6], db[6];
    mesh::tetDihedralAngles(a.point(p[0]), a.point(p[1]), a.point(p[2]), a.point(p[3]), da);
    mesh::tetDihedralAngles(b.point(q[0]), b.point(q[1]), b.point(q[2]), b.point(q[3]), db);
    for (int k = 0; k < 6; ++k) worst = std::max(worst, std::abs(da[k] - db[k]));
  }
  EXPECT_LE(worst, 1e-6) << "largest change of a dihedral angle (degrees) at scale " << s;
}

void checkCase(const Case& c) {
  model::Model unit = c.load();
  const double diag = unit.boundingBox().diagonal();
  driver::PipelineResult ref = meshAt(unit, c, 1.0);
  ASSERT_GT(ref.mesh.count(mesh::Topo::Tet), 0);
  c.expectDone(ref);
  for (double s : kScales) {
    SCOPED_TRACE(c.file + " at scale " + num(s));
    model::Model scaled = model::scaledModel(unit, s);
    driver::PipelineResult r = meshAt(unit, c, s);
    expectSameUpToScale(ref.mesh, r.mesh, s, diag);
    // Parameters mapped back from Gmsh's canonical copy give the vertices' own points.
    int offFace = 0;
    for (mesh::Entity v : r.mesh.entities(0)) {
      const EntityId on = r.mesh.classification(v);
      if (on.dim == 2 && (scaled.facePoint(on.tag, r.mesh.param(v)) - r.mesh.point(v)).norm() > 1e-9 * s * diag)
        ++offFace;
    }
    EXPECT_EQ(offFace, 0) << "face vertices whose parameters give another point";
    ASSERT_EQ(r.layerReport.has_value(), ref.layerReport.has_value());
    if (ref.layerReport) {
      EXPECT_EQ(r.layerReport->layerTets, ref.layerReport->layerTets);
      EXPECT_NEAR(r.layerReport->coverage, ref.layerReport->coverage, 1e-12);
      EXPECT_NEAR(r.layerReport->thinnedShare, ref.layerReport->thinnedShare, 1e-12);
    }
    ASSERT_EQ(r.thickness.size(), ref.thickness.size());
    for (size_t k = 0; k < ref.thickness.size(); ++k) {
      EXPECT_EQ(r.thickness[k].after.minThrough, ref.thickness[k].after.minThrough);
      EXPECT_EQ(r.thickness[k].after.deficient, ref.thickness[k].after.deficient);
      ASSERT_EQ(r.thickness[k].bodies.size(), ref.thickness[k].bodies.size());
      for (size_t b = 0; b < ref.thickness[k].bodies.size(); ++b)
        EXPECT_EQ(r.thickness[k].bodies[b].remeshed, ref.thickness[k].bodies[b].remeshed);
    }
  }
}

// A factor such as 1e-3 is not a power of two, and the meshes cannot be equal entity for
// entity, for two reasons. The scaled CAD differs from the part in the last bits of its
// coordinates, and a surface mesher's discrete choices (which point to insert next, which
// edge to swap) flip on such round-off here and there: the layered bracket scaled by 1e-3
// and back by 1e3 meshes with 27821 vertices against 27782 (0.14%). And the canonical copy
// (common/Normalise.h) is scaled by a power of two, so the copy of a part at 1e-3 is 1.024
// times the part's own copy (1e-3 * 2^10), where Gmsh's absolute constants act slightly
// differently (0.4% on the bracket, 0.6% on the washer at 1e3). No canonical form can be
// exact for both factors of 2 and of 10 (their products are dense in the reals), and only
// a power of two makes a scaling exact both ways, which the tests above need. Each of
// these moves vertices locally; a length that galm or Gmsh took as absolute would change
// the sizes, and the counts, by a power of the factor. kRoundOffCountShare separates the two.
constexpr double kRoundOffCountShare = 0.02;

void checkCaseInOtherUnits(const Case& c, std::initializer_list<double> scales = {1e-3, 1e3}) {
  model::Model unit = c.load();
  driver::PipelineResult ref = meshAt(unit, c, 1.0);
  for (double s : scales) {
    SCOPED_TRACE(c.file + " at scale " + num(s));
    driver::PipelineResult r = meshAt(unit, c, s);
    c.expectDone(r);
    for (mesh::Topo t : {mesh::Topo::Vertex, mesh::Topo::Triangle, mesh::Topo::Tet}) {
      const double n = ref.mesh.count(t);
      EXPECT_LE(std::abs(r.mesh.count(t) - n), kRoundOffCountShare * n) << "topology " << int(t);
    }
    ASSERT_EQ(r.layerReport.has_value(), ref.layerReport.has_value());
    if (ref.layerReport) {
      EXPECT_NEAR(r.layerReport->coverage, ref.layerReport->coverage, kRoundOffCountShare);
    }
  }
}

Case layeredBracket() {
  // samples/bracket.yaml without its box selector (coordinates are not lengths).
  return {"bracket.step",
          [](double s) {
            return "size: " + num(4 * s) +
                   "\nfaces:\n"
                   "  - select: all\n    layers: {first: " + num(0.05 * s) + ", count: 8, total: " + num(1.0 * s) +
                   ", law: geometric}\n"
                   "  - select: [0, 1]\n    layers: none\n"
                   "  - select: 5\n    size: " + num(1.5 * s) + "\n    layers: {first: " + num(0.02 * s) +
                   ", ratio: 1.2, count: 10}\n"
                   "edges:\n  - select: [0, 1, 2]\n    size: " + num(1.0 * s) +
                   "\nregions:\n  - select: all\n    size: " + num(3.5 * s) + "\n";
          },
          [](const driver::PipelineResult& r) {
            ASSERT_TRUE(r.layerReport.has_value());
            EXPECT_GT(r.layerReport->coverage, 0.9);
          },
          {}};
}

Case thickenedWasher() {
  return {"washer.step",
          [](double s) { return "size: " + num(2 * s) + "\nthickness:\n  - select: all\n    elements: 4\n"; },
          [](const driver::PipelineResult& r) {
            ASSERT_EQ(r.thickness.size(), 1u);
            EXPECT_EQ(r.thickness[0].after.minThrough, 4);
            ASSERT_EQ(r.thickness[0].bodies.size(), 1u);
            EXPECT_TRUE(r.thickness[0].bodies[0].remeshed) << r.thickness[0].bodies[0].reason;
          },
          {}};
}

// The wing stub on a symmetry plane (model/Construct.h): layers on the wing, blends around
// its sharp trailing edge, and junction curves on the plane at its root.
Case layeredWingStub() {
  Case c;
  c.file = "wing stub";
  c.build = [] { return model::makeWingStubOnWall(1.0, 0.6, 1.0); };
  c.attributes = [](double s) {
    model::Model m = model::makeWingStubOnWall(1.0, 0.6, 1.0);
    std::string yaml = "size: " + num(0.05 * s) + "\nfaces:\n";
    for (int f = 0; f < m.count(2); ++f) {
      const Vec3 x = m.centroid(EntityId{2, f});
      if (std::abs(x.x()) < 0.9 && std::abs(x.z()) < 0.9 && x.y() > -1 + 1e-9 && x.y() < 0.9)
        yaml += "  - select: " + std::to_string(f) + "\n    layers: {first: " + num(0.01 * s) +
                ", ratio: 1.2, count: 5}\n";
    }
    return yaml;
  };
  c.expectDone = [](const driver::PipelineResult& r) {
    ASSERT_TRUE(r.layerReport.has_value());
    EXPECT_GT(r.layerReport->coverage, 0.9);
  };
  return c;
}

}  // namespace

// OCCT does not scale the wing stub exactly: its tip edges (B-splines of the profile moved
// along the span) come back from 2^-10 and 2^10 of their size 5.5e-14 off, so the scaled
// stub is the part only up to round-off, as at 1e-3, and is compared as there.
TEST(ScaleInvariance, LayeredWingStubMeshesAlikeAtEveryScale) {
  checkCaseInOtherUnits(layeredWingStub(), {1.0 / 1024, 1024.0, 1e-3, 1e3});
}

TEST(ScaleInvariance, BracketMeshesAlikeAtEveryScale) {
  // The default size (a fraction of the bounding-box diagonal) and curvature sizing.
  checkCase({"bracket.step", [](double) { return std::string(); },
             [](const driver::PipelineResult& r) { EXPECT_FALSE(r.layerReport.has_value()); },
             {}});
}

TEST(ScaleInvariance, LayeredBracketMeshesAlikeAtEveryScale) { checkCase(layeredBracket()); }

TEST(ScaleInvariance, WasherRebuiltWithFourThroughAtEveryScale) { checkCase(thickenedWasher()); }

TEST(ScaleInvariance, LayeredBracketInMetresAndMicrometresMeshesAlike) { checkCaseInOtherUnits(layeredBracket()); }

TEST(ScaleInvariance, WasherInMetresAndMicrometresRebuiltAlike) { checkCaseInOtherUnits(thickenedWasher()); }
