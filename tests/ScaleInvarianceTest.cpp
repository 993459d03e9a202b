// A model at another scale (model/Scaled.h): the same numbering, names and measures scaled
// exactly, and a clear error for a factor that is not positive and finite. (The tests that
// mesh a part at 2^-10 and 2^10 of its size and compare live on the branch
// scale-normalisation with Gmsh's normalised input; see the README's *Units*.)
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>

#include "common/Error.h"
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
