// `galm mesh --attrib` sizes on a real case: on the DLR-F6 fluid domain (a 1500 x 700 x 600
// box around a wing-body), two planar box faces selected by bounding box get a size well
// below the global one, one as a constant and one as an expression (Gmsh's size callback),
// and their measured mean edge lengths must follow the request within 30%.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "attrib/AttributeSet.h"
#include "driver/Pipeline.h"

using namespace galm;

namespace {

std::string num(double v) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.9g", v);
  return buf;
}

}  // namespace

TEST(AttribExternal, PerFaceSizesOnDlrF6Domain) {
  model::Model model = model::Model::load(std::string(GALM_EXTERNAL_DIR) + "/dlr_f6_box_domain.brep");
  const model::Box box = model.boundingBox();
  const Vec3 d = box.hi - box.lo;
  const double eps = 1e-3 * d.norm();
  // The far face x = xmax and the top face z = zmax of the domain, by bounding box.
  auto plane = [&](int axis, double at) {
    Vec3 lo = box.lo - Vec3::Constant(eps), hi = box.hi + Vec3::Constant(eps);
    lo[axis] = at - eps;
    hi[axis] = at + eps;
    return "[" + num(lo.x()) + ", " + num(lo.y()) + ", " + num(lo.z()) + ", " + num(hi.x()) + ", " +
           num(hi.y()) + ", " + num(hi.z()) + "]";
  };
  const double global = 100.0, constant = 25.0, expr = 30.0;
  const std::string text = "size: " + num(global) + "\nfaces:\n  - select: {inside: " +
                           plane(0, box.hi.x()) + "}\n    size: " + num(constant) +
                           "\n  - select: {inside: " + plane(2, box.hi.z()) +
                           "}\n    size: \"" + num(expr) + " + 0*x\"\n";
  auto set = std::make_shared<attrib::AttributeSet>(attrib::parseAttributes(text, "sizes.yaml", model));
  std::vector<int> farFaces, topFaces;
  for (int f = 0; f < model.count(2); ++f)
    if (set->faceSizes()[f]) (set->faceSizes()[f]->rule == 0 ? farFaces : topFaces).push_back(f);
  ASSERT_EQ(farFaces.size(), 1u) << text;
  ASSERT_EQ(topFaces.size(), 1u) << text;
  EXPECT_FALSE(set->faceSizeIsConstant(topFaces[0]));

  driver::PipelineOptions options;
  options.fillVolume = false;
  options.attributes = set;
  driver::PipelineResult result = driver::runPipeline(model, options);
  std::vector<double> h = driver::meanEdgeLengthOnFaces(result.mesh, model);
  const double hFar = h[farFaces[0]], hTop = h[topFaces[0]];
  EXPECT_NEAR(hFar / constant, 1.0, 0.3);
  EXPECT_NEAR(hTop / expr, 1.0, 0.3);
  // The other planar box faces stay coarser (near the shared edges they grade down).
  for (int f = 0; f < model.count(2); ++f) {
    model::Box b = model.boundingBox(EntityId{2, f});
    const Vec3 e = b.hi - b.lo;
    const bool boxFace = (e.array() > 0.9 * d.array()).count() == 2;
    if (!boxFace || f == farFaces[0] || f == topFaces[0]) continue;
    EXPECT_GT(h[f], 1.4 * constant) << "face " << f;
  }
}
