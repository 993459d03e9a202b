// Scale invariance (issue 22, item 6): a model at another scale (model/Scaled.h) keeps its
// numbering, names and measures; a bad factor is a clear error; the canonical frame
// (common/Normalise.h) and the canonical copy (model/Canonical.h) are the same for a part
// in any units; and the pipeline gives the same mesh, up to the scale, for a part at 2^-10,
// 2^10, 1e-3 and 1e3 of its size.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <functional>
#include <initializer_list>
#include <limits>
#include <map>
#include <memory>
#include <string>

#include "attrib/AttributeSet.h"
#include "common/Error.h"
#include "common/Normalise.h"
#include "driver/Pipeline.h"
#include "mesh/Quality.h"
#include "model/Canonical.h"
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

TEST(ScaleInvariance, NormalisingFactorBringsEveryDiagonalToTheCanonicalOne) {
  for (double d : {1e-9, 0.3, 0.5, 0.99, 1.0, 7.0, 64.0, 127.9, 1e3, 4096.0, 1e12}) {
    const double f = normalisingFactor(d);
    EXPECT_NEAR(d * f, kNormalisedDiagonal, 1e-15 * kNormalisedDiagonal) << d;
    EXPECT_EQ(normalisingFactor(d * 1024), f / 1024) << d;  // exact under powers of two
  }
  EXPECT_EQ(normalisingFactor(0.0), 1.0);
  EXPECT_EQ(normalisingFactor(std::numeric_limits<double>::infinity()), 1.0);
}

TEST(ScaleInvariance, CanonicalRoundingMakesNeighbouringRealsEqual) {
  // Two values a few units in the last place apart round to the same bits, unless they
  // straddle a rounding boundary (one in 2^20 or so: these do not).
  for (double v : {1.0 / 3, 12.5 * 1.1, -97.123456789, 1e-7 * 3.3, 4.2e5}) {
    const double w = v * (1 + 4 * std::numeric_limits<double>::epsilon());
    EXPECT_EQ(canonicalReal(w), canonicalReal(v)) << v;
    EXPECT_NEAR(canonicalReal(v), v, std::ldexp(std::abs(v), -kCanonicalBits)) << v;
    EXPECT_EQ(canonicalCoordinate(v + 1e-14), canonicalCoordinate(v)) << v;
    EXPECT_NEAR(canonicalCoordinate(v), v, std::ldexp(kNormalisedDiagonal, -kCanonicalBits)) << v;
  }
  EXPECT_EQ(canonicalReal(3.0), 3.0);  // integers keep their value (BREP indices)
  EXPECT_EQ(canonicalReal(-1234567.0), -1234567.0);
  EXPECT_EQ(canonicalReal(3e-17), 0.0);  // the residue of a cancelled sum
  EXPECT_EQ(canonicalReal(0.0), 0.0);
}

TEST(ScaleInvariance, CanonicalCopyIsTheScaledModelRoundedAndNumberedAlike) {
  model::Model m = bracket();
  const double f = normalisingFactor(m.boundingBox().diagonal());
  model::CanonicalCopy c = model::canonicalModel(m, f);
  EXPECT_EQ(c.unrounded, "");
  model::Model s = model::scaledModel(m, f);
  for (int d = 0; d < 4; ++d) ASSERT_EQ(c.model.count(d), m.count(d));
  for (int d = 1; d < 4; ++d)
    for (int t = 0; t < m.count(d); ++t) {
      const double expect = s.measure(EntityId{d, t});
      EXPECT_NEAR(c.model.measure(EntityId{d, t}), expect, 1e-8 * expect) << toString(EntityId{d, t});
      EXPECT_EQ(c.model.name(EntityId{d, t}), m.name(EntityId{d, t}));
    }
  // The part in metres (1e-3, with round-off) has the same canonical copy, bit for bit:
  // the same vertices and the same surface points at the same parameters.
  model::Model metres = model::scaledModel(m, 1e-3);
  model::CanonicalCopy k = model::canonicalModel(metres, normalisingFactor(metres.boundingBox().diagonal()));
  EXPECT_EQ(k.unrounded, "");
  for (int v = 0; v < m.count(0); ++v) EXPECT_EQ(k.model.vertexPoint(v), c.model.vertexPoint(v)) << v;
  for (int t = 0; t < m.count(2); ++t) {
    const Vec2 uv = c.model.closestPointOnFace(t, c.model.centroid(EntityId{2, t})).param;
    EXPECT_EQ(k.model.facePoint(t, uv), c.model.facePoint(t, uv)) << "face " << t;
  }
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
// The whole pipeline at 2^-10, 2^10, 1e-3 and 1e3 of a part's size, every length of the
// request scaled alike, against the part at its own size. Powers of two scale exactly in
// floating point; 1e-3 does not (and OCCT rebuilds some scaled curves with round-off), but
// Gmsh and TetGen mesh a canonical copy rounded to the same bits, and the repairs run in the
// canonical frame (common/Normalise.h). So any difference comes from an absolute constant
// somewhere in galm or in what it calls, or from a choice made by round-off: the mesh must
// be the same up to the scale, entity for entity (the tets by their vertices).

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
  // The same tets, each by its vertices, with the same dihedral angles. Their slots may
  // come in another order: the wing stub at 1e3 numbers its triangles otherwise from the
  // layer stage on, and 3 of its 130k tets then take one another's slots in the fill's
  // repair, which reuses the slots of the tets it replaces.
  auto sortedCorners = [](const mesh::Mesh& m, mesh::Entity t) {
    std::array<mesh::Entity, 4> v;
    const auto vs = m.vertices(t);
    for (int k = 0; k < 4; ++k) v[size_t(k)] = vs[k];
    std::sort(v.begin(), v.end(), [](mesh::Entity x, mesh::Entity y) { return x.index < y.index; });
    return v;
  };
  auto key = [](const std::array<mesh::Entity, 4>& v) {
    return std::array<int, 4>{v[0].index, v[1].index, v[2].index, v[3].index};
  };
  std::map<std::array<int, 4>, mesh::Entity> tetOf;
  for (mesh::Entity t : a.entities(3)) tetOf.emplace(key(sortedCorners(a, t)), t);
  int unmatched = 0;
  double worst = 0;
  for (mesh::Entity t : b.entities(3)) {
    const auto q = sortedCorners(b, t);
    const auto hit = tetOf.find(key(q));
    if (hit == tetOf.end()) {
      ++unmatched;
      continue;
    }
    const auto p = sortedCorners(a, hit->second);
    double da[6], db[6];
    mesh::tetDihedralAngles(a.point(p[0]), a.point(p[1]), a.point(p[2]), a.point(p[3]), da);
    mesh::tetDihedralAngles(b.point(q[0]), b.point(q[1]), b.point(q[2]), b.point(q[3]), db);
    for (int k = 0; k < 6; ++k) worst = std::max(worst, std::abs(da[k] - db[k]));
  }
  EXPECT_EQ(unmatched, 0) << "tets with other vertices at scale " << s;
  EXPECT_LE(worst, 1e-6) << "largest change of a dihedral angle (degrees) at scale " << s;
}

// The factors: powers of two (exact in floating point) and of ten (the part in metres and
// in micrometres, with round-off).
constexpr double kPipelineScales[] = {1.0 / 1024, 1024.0, 1e-3, 1e3};

void checkCase(const Case& c) {
  model::Model unit = c.load();
  const double diag = unit.boundingBox().diagonal();
  driver::PipelineResult ref = meshAt(unit, c, 1.0);
  ASSERT_GT(ref.mesh.count(mesh::Topo::Tet), 0);
  c.expectDone(ref);
  for (double s : kPipelineScales) {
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

// The wing stub's tip edges (B-splines of the profile moved along the span) come back from
// OCCT's scaling, by 2^-10 and 2^10 as well, 5.5e-14 off: its canonical copy is the same
// all the same. Its vertex blends at the trailing edge on the symmetry plane hold chains of
// directions on one great circle, whose triangulation round-off once chose.
TEST(ScaleInvariance, LayeredWingStubGivesTheSameMeshAtEveryScale) { checkCase(layeredWingStub()); }

TEST(ScaleInvariance, BracketGivesTheSameMeshAtEveryScale) {
  // The default size (a fraction of the bounding-box diagonal) and curvature sizing.
  checkCase({"bracket.step", [](double) { return std::string(); },
             [](const driver::PipelineResult& r) { EXPECT_FALSE(r.layerReport.has_value()); },
             {}});
}

TEST(ScaleInvariance, LayeredBracketGivesTheSameMeshAtEveryScale) { checkCase(layeredBracket()); }

TEST(ScaleInvariance, WasherRebuiltWithFourThroughGivesTheSameMeshAtEveryScale) { checkCase(thickenedWasher()); }
