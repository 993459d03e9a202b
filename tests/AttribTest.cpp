// Attribute files: expressions, selections on a model with named faces, overrides, `into`,
// and every validation error with its exact line and column.
#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <thread>
#include <vector>

#include "attrib/AttributeSet.h"
#include "attrib/Expression.h"
#include "common/Error.h"
#include "model/Construct.h"

using namespace galm;
using namespace galm::attrib;

namespace {

// The errors of `text` on `model`, one per line ("" if it resolves).
std::string errorsOf(const std::string& text, const model::Model& model) {
  try {
    parseAttributes(text, "t.yaml", model);
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::Input);
    return e.what();
  }
  return "";
}

model::Model unitBox() { return model::makeBox(Vec3(0, 0, 0), Vec3(1, 1, 1)); }

// The face of the unit box at x = 0, found by geometry (the numbering is OCCT's).
int faceAt(const model::Model& m, int axis, double value) {
  for (int f = 0; f < m.count(2); ++f) {
    model::Box b = m.boundingBox(EntityId{2, f});
    if (std::abs(b.lo[axis] - value) < 1e-6 && std::abs(b.hi[axis] - value) < 1e-6) return f;
  }
  return -1;
}

}  // namespace

TEST(Expression, ConstantsAndFormulas) {
  SourceMark m{"f", 1, 1};
  Expression c = Expression::parse("0.25", m);
  EXPECT_TRUE(c.isConstant());
  EXPECT_DOUBLE_EQ(c.evaluate(Vec3(5, 5, 5)), 0.25);
  EXPECT_TRUE(Expression::parse("1/4 + pi - pi", m).isConstant());
  Expression f = Expression::parse("0.005 + x^(1/5)*exp(x^(1/5))/(50*exp(1))", m);
  EXPECT_FALSE(f.isConstant());
  const double x = 0.3;
  EXPECT_NEAR(f.evaluate(Vec3(x, 0, 0)),
              0.005 + std::pow(x, 0.2) * std::exp(std::pow(x, 0.2)) / (50 * std::exp(1.0)), 1e-12);
  EXPECT_NEAR(Expression::parse("x + 2*y + 3*z + e", m).evaluate(Vec3(1, 1, 1)), 6 + M_E, 1e-12);
  EXPECT_TRUE(std::isnan(Expression::parse("sqrt(x)", m).evaluate(Vec3(-1, 0, 0))));
}

// The layer stage evaluates the attribute formulas from several threads at once; copies of
// one formula share its evaluator.
TEST(Expression, CopiesOfAFormulaEvaluateRightOnSeveralThreadsAtOnce) {
  const Expression f = Expression::parse("x + 2*y + 3*z", SourceMark{"f", 1, 1});
  std::atomic<int> wrong{0};
  std::vector<std::thread> threads;
  for (int k = 0; k < 4; ++k)
    threads.emplace_back([f, k, &wrong] {
      for (int i = 0; i < 20000; ++i) {
        const Vec3 p(k, i, -k);
        if (f.evaluate(p) != double(k) + 2.0 * i - 3.0 * k) ++wrong;
      }
    });
  for (std::thread& t : threads) t.join();
  EXPECT_EQ(wrong.load(), 0);
}

TEST(Expression, ParseErrorIsLocated) {
  try {
    Expression::parse("2*(x+", SourceMark{"a.yaml", 4, 12});
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::Input);
    EXPECT_EQ(std::string(e.what()).rfind("a.yaml:4:12: cannot parse expression '2*(x+'", 0), 0u)
        << e.what();
  }
}

TEST(AttributeSet, NameAndBoxSelection) {
  model::Model m = unitBox();
  const int left = faceAt(m, 0, 0.0), right = faceAt(m, 0, 1.0), bottom = faceAt(m, 2, 0.0);
  ASSERT_GE(left, 0);
  ASSERT_GE(right, 0);
  ASSERT_GE(bottom, 0);
  m.setName(EntityId{2, left}, "wing_left");
  m.setName(EntityId{2, right}, "wing_right");
  m.setName(EntityId{2, bottom}, "floor");
  AttributeSet set = parseAttributes(R"(
size: 0.2
faces:
  - select: all
    layers: {first: 0.001, count: 10, total: 0.05, law: geometric}
  - select: "wing*"
    size: 0.01
    layers: {first: 0.001, ratio: 1.2, count: 12, into: 0}
  - select: {inside: [-0.01, -0.01, -0.01, 1.01, 1.01, 0.01]}   # the floor z = 0
    layers: none
)", "t.yaml", m);
  EXPECT_EQ(set.layers().size(), 5u);  // 6 faces, the floor without layers
  EXPECT_EQ(set.layersOf(FaceUse{bottom, -1}), nullptr);
  EXPECT_EQ(set.layerRuleOf(FaceUse{bottom, -1}), 2);
  for (int f = 0; f < m.count(2); ++f) {
    const bool wing = f == left || f == right;
    EXPECT_EQ(set.faceSizes()[f].has_value(), wing) << f;
    if (wing) {
      EXPECT_DOUBLE_EQ(set.faceSizeAt(f, Vec3::Zero()), 0.01);
    }
    if (f == bottom) continue;
    const int use = m.regionOf(FaceUse{f, -1}) ? -1 : +1;
    const UseLayers* l = set.layersOf(FaceUse{f, use});
    ASSERT_NE(l, nullptr) << f;
    EXPECT_EQ(l->rule, wing ? 1 : 0);
    LayerStack s = set.stackAt(*l, m.centroid(EntityId{2, f}));
    EXPECT_EQ(s.count, wing ? 12 : 10);
    EXPECT_NEAR(s.first, 0.001, 1e-12);
    if (!wing) {
      EXPECT_NEAR(s.total, 0.05, 1e-9);
    }
  }
  EXPECT_DOUBLE_EQ(*set.globalSize(), 0.2);
  EXPECT_TRUE(set.warnings().empty());
}

TEST(AttributeSet, InterfaceUsesAndInto) {
  model::Model m = model::makeTwoBoxes();
  int shared = -1;
  for (int f = 0; f < m.count(2); ++f)
    if (m.faceType(f) == model::FaceType::Interface) shared = f;
  ASSERT_GE(shared, 0);
  const std::string id = std::to_string(shared);
  // Default: layers on both uses of the interface; `into: 1` keeps one.
  AttributeSet both = parseAttributes("faces:\n  - select: " + id + "\n    layers: {first: 0.01, count: 3, ratio: 1.1}\n", "t.yaml", m);
  ASSERT_EQ(both.layers().size(), 2u);
  EXPECT_NE(both.layers()[0].region, both.layers()[1].region);
  AttributeSet one = parseAttributes("faces:\n  - select: " + id + "\n    layers: {first: 0.01, count: 3, ratio: 1.1, into: 1}\n", "t.yaml", m);
  ASSERT_EQ(one.layers().size(), 1u);
  EXPECT_EQ(one.layers()[0].region, 1);
  EXPECT_EQ(m.regionOf(one.layers()[0].use), std::optional<int>(1));
  // A face of the first box only does not bound region 1.
  int own = -1;
  for (int f = 0; f < m.count(2) && own < 0; ++f)
    if (m.faceType(f) == model::FaceType::Boundary && m.regionOf(FaceUse{f, -1}).value_or(m.regionOf(FaceUse{f, 1}).value_or(-1)) == 0) own = f;
  ASSERT_GE(own, 0);
  EXPECT_EQ(errorsOf("faces:\n  - select: " + std::to_string(own) +
                         "\n    layers: {first: 0.01, count: 3, ratio: 1.1, into: 1}\n", m),
            "t.yaml:3:55: face " + std::to_string(own) + " does not bound region 1 (it bounds region 0)");
}

TEST(AttributeSet, ThicknessAndRegionSizes) {
  model::Model m = model::makeTwoBoxes();
  AttributeSet set = parseAttributes(R"(
regions:
  - select: all
    size: 0.3
  - select: 1
    size: "0.1 + 0*x"
thickness:
  - select: all
    elements: 4
  - faces: [0, 2]
    elements: 6
)", "t.yaml", m);
  ASSERT_EQ(set.thickness().size(), 4u);
  EXPECT_EQ(set.thickness()[0].entity, (EntityId{3, 0}));
  EXPECT_EQ(set.thickness()[0].elements, 4);
  EXPECT_EQ(set.thickness()[2].entity, (EntityId{2, 0}));
  EXPECT_EQ(set.thickness()[3].elements, 6);
  for (int f = 0; f < m.count(2); ++f) {
    bool inR1 = false;
    for (int s : {-1, 1}) inR1 = inR1 || m.regionOf(FaceUse{f, s}) == std::optional<int>(1);
    EXPECT_DOUBLE_EQ(set.faceSizeAt(f, Vec3::Zero()), inR1 ? 0.1 : 0.3) << f;
  }
}

TEST(AttributeSet, UnusedAndOverriddenRulesWarn) {
  model::Model m = unitBox();
  AttributeSet set = parseAttributes(R"(faces:
  - select: all
    size: 0.5
  - select: "nothing*"
    size: 0.1
  - select: all
    size: 0.2
)", "t.yaml", m);
  ASSERT_EQ(set.warnings().size(), 2u);
  EXPECT_EQ(set.warnings()[0], "t.yaml:2:5: warning: faces[0] is overridden everywhere by later rules");
  EXPECT_EQ(set.warnings()[1], "t.yaml:4:13: warning: faces[1] selects no face");
}

// Every validation error, with its exact line and column, all reported at once.
TEST(AttributeSet, ValidationErrorsAreLocatedAndCollected) {
  model::Model m = unitBox();
  const std::string text =
      "size: 0.1\n"                                                     // 1
      "colour: red\n"                                                   // 2 unknown key
      "faces:\n"                                                        // 3
      "  - select: all\n"                                               // 4
      "    layers: {first: 0.02, total: 0.01, count: 3}\n"              // 5 first > total
      "  - select: 0\n"                                                 // 6
      "    layers: {first: 0.001, count: 0, ratio: 1.2}\n"              // 7 count < 1
      "  - select: 1\n"                                                 // 8
      "    layers: {first: 0.001, count: 4, ratio: 0.8}\n"              // 9 ratio < 1
      "  - select: 2\n"                                                 // 10
      "    layers: {first: -0.001, count: 4, ratio: 1.1}\n"             // 11 non-positive
      "  - select: 3\n"                                                 // 12
      "    layers: {first: \"0.01*(x+\", count: 4, ratio: 1.1}\n"       // 13 parse error
      "  - select: 4\n"                                                 // 14
      "    layers: {first: \"log(x - 2)\", count: 4, ratio: 1.1}\n"     // 15 non-finite
      "  - select: 5\n"                                                 // 16
      "    size: [1, 2]\n"                                              // 17 wrong type
      "  - select: 40\n"                                                // 18 no such face
      "    size: 0.1\n"                                                 // 19
      "  - select: 5\n"                                                 // 20
      "    layers: {first: 0.001, cuont: 4}\n"                          // 21 unknown key
      "  - select: 5\n"                                                 // 22
      "    layers: {first: 0.001, count: 4, law: cubic}\n"              // 23 bad law
      "thickness:\n"                                                    // 24
      "  - select: all\n"                                               // 25
      "    elements: 0\n";                                              // 26 non-positive
  const std::string errors = errorsOf(text, m);
  const char* expected[] = {
      "t.yaml:2:1: unknown key 'colour' in the attribute file (expected size, faces, edges, regions, thickness)",
      "t.yaml:13:21: cannot parse expression '0.01*(x+'",
      "t.yaml:17:11: size must be a number or an expression in x, y, z, got a list",
      "t.yaml:21:28: unknown key 'cuont' in layers (expected first, total, ratio, count, law, into, alpha)",
      "t.yaml:23:43: law must be geometric, exponential or adaptive, got 'cubic'",
      "t.yaml:26:15: elements must be a whole number >= 1, got '0'",
      "t.yaml:18:13: no face 40 (the model has faces 0..5)",
      "t.yaml:5:21: face 0: first layer 0.02 is thicker than the total 0.01",  // first > total, at the first face it is checked on
      "t.yaml:7:35: face 0: count must be at least 1, got 0",
      "t.yaml:9:45: face 1: ratio must be >= 1, got 0.8",
      "t.yaml:11:21: face 2: first layer must be positive, got -0.001",
      "t.yaml:15:21: face 4: first layer 'log(x - 2)' is not a number at (",
  };
  for (const char* e : expected) EXPECT_NE(errors.find(e), std::string::npos) << e << "\n---\n" << errors;
  // One line per problem, nothing else.
  EXPECT_EQ(std::count(errors.begin(), errors.end(), '\n') + 1, long(std::size(expected))) << errors;
}

TEST(AttributeSet, SyntaxErrorAndTypeErrors) {
  model::Model m = unitBox();
  EXPECT_EQ(errorsOf("faces:\n  - select: all\n    size: [0.1\n", m).rfind("t.yaml:4:1: YAML: ", 0), 0u);
  EXPECT_EQ(errorsOf("faces: 3\n", m), "t.yaml:1:8: faces must be a list of rules (each starting with '- '), got '3'");
  EXPECT_EQ(errorsOf("faces:\n  - select: all\n", m), "t.yaml:2:5: a face rule sets nothing: give layers, size or bc");
  EXPECT_EQ(errorsOf("faces:\n  - size: 1\n", m), "t.yaml:2:5: a face rule needs 'select'");
  EXPECT_EQ(errorsOf("size: \"x\"\n", m),
            "t.yaml:1:7: the global size must be a number (use face, edge or region rules for sizes that vary in space)");
  EXPECT_EQ(errorsOf("edges:\n  - select: all\n    size: \"0.1 - x\"\n", m).rfind("t.yaml:3:11: edge ", 0), 0u);
  EXPECT_EQ(errorsOf("faces:\n  - select: {inside: [0, 0, 0, 1, 1]}\n    size: 1\n", m),
            "t.yaml:2:22: inside must be a list of 6 numbers [xmin, ymin, zmin, xmax, ymax, zmax], got a list of 5");
  EXPECT_EQ(errorsOf("faces:\n  - select: all\n    layers: {first: {yplus: 1, reynolds: -5, length: 1}, count: 5, ratio: 1.1}\n", m)
                .rfind("t.yaml:3:42: face 0: reynolds must be positive, got -5", 0), 0u);
  EXPECT_EQ(errorsOf("", m), "t.yaml: the attribute file is empty");
}

TEST(AttributeSet, YPlusFirstLayer) {
  model::Model m = unitBox();
  AttributeSet set = parseAttributes(
      "faces:\n  - select: all\n    layers: {first: {yplus: 1, reynolds: 1e6, length: 1.0}, count: 5, ratio: 1.2}\n",
      "t.yaml", m);
  ASSERT_EQ(set.layers().size(), 6u);
  LayerParams p = set.paramsAt(set.layers()[0], Vec3::Zero());
  ASSERT_TRUE(p.first.has_value());
  EXPECT_DOUBLE_EQ(*p.first, firstLayerFromYPlus(1, 1e6, 1.0));
}

TEST(AttributeSet, MissingFileNamesIt) {
  model::Model m = unitBox();
  try {
    loadAttributes("/nonexistent/attr.yaml", m);
    FAIL();
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::Input);
    EXPECT_NE(std::string(e.what()).find("/nonexistent/attr.yaml"), std::string::npos);
  }
}

// `bc:` on face rules: each of the five words, the last rule that sets a face's type wins,
// a face no rule types has none, and a wrong word is an error naming the line and the words.
TEST(AttributeSet, BoundaryTypesOfFaceRules) {
  model::Model m = unitBox();
  const AttributeSet set = parseAttributes(
      "faces:\n  - select: all\n    bc: wall\n  - select: [1]\n    bc: symmetry\n  - select: [2]\n    bc: inflow\n"
      "  - select: [3]\n    bc: outflow\n  - select: [4]\n    bc: farfield\n  - select: [5]\n    size: 0.1\n",
      "t.yaml", m);
  EXPECT_EQ(set.boundaryTypeOf(0), BoundaryType::Wall);
  EXPECT_EQ(set.boundaryTypeOf(1), BoundaryType::Symmetry);
  EXPECT_EQ(set.boundaryTypeOf(2), BoundaryType::Inflow);
  EXPECT_EQ(set.boundaryTypeOf(3), BoundaryType::Outflow);
  EXPECT_EQ(set.boundaryTypeOf(4), BoundaryType::Farfield);
  EXPECT_EQ(set.boundaryTypeOf(5), BoundaryType::Wall);  // a size rule leaves the type alone
  const AttributeSet untyped = parseAttributes("faces:\n  - select: all\n    size: 0.1\n", "t.yaml", m);
  EXPECT_FALSE(untyped.boundaryTypeOf(0).has_value());
  EXPECT_EQ(errorsOf("faces:\n  - select: all\n    bc: slip\n", m),
            "t.yaml:3:9: bc must be one of wall, symmetry, inflow, outflow, farfield, got 'slip'");
  EXPECT_EQ(errorsOf("faces:\n  - select: all\n    bc: [wall]\n", m),
            "t.yaml:3:9: bc must be one of wall, symmetry, inflow, outflow, farfield, got a list");
}
