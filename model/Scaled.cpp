// A model at another scale (Scaled.h). BRepBuilderAPI_Transform with a scale rebuilds the
// geometry (a location may not scale), structure for structure, so the copy's sub-shapes
// follow the model's one to one.

#include <cmath>

#include <BRepBuilderAPI_Transform.hxx>
#include <gp_Trsf.hxx>

#include "model/ModelImpl.h"
#include "model/Scaled.h"

namespace galm::model {

namespace {

gp_Trsf scaling(double factor) {
  gp_Trsf t;
  t.SetScale(gp_Pnt(0, 0, 0), factor);
  return t;
}

void checkFactor(const Model& model, double factor) {
  if (!(factor > 0) || !std::isfinite(factor))
    throwInput(model.sourceName() + ": scale factor must be positive and finite, got " +
               std::to_string(factor));
}

// The scaled copy of a shape; throws Error(Input) naming the model if OCCT fails.
BRepBuilderAPI_Transform transformed(const ModelImpl& impl, double factor) {
  try {
    BRepBuilderAPI_Transform t(impl.shape, scaling(factor), /*copy=*/true);
    if (!t.IsDone()) throwInput(impl.source + ": OCCT could not scale the model");
    return t;
  } catch (const Standard_Failure& failure) {
    rethrowOcc(failure, impl.source, "scaling the model failed");
  }
}

}  // namespace

Model scaledModel(const Model& model, double factor) {
  checkFactor(model, factor);
  const ModelImpl& m = ModelImpl::of(model);
  BRepBuilderAPI_Transform t = transformed(m, factor);
  ConformResult scaled;
  scaled.shape = t.Shape();
  scaled.warnings = m.warnings;
  for (int d = 0; d < 4; ++d)
    for (int tag = 0; tag < m.maps[d].Extent(); ++tag)
      if (!m.names[d][tag].empty())
        scaled.names.push_back({t.ModifiedShape(m.maps[d].FindKey(tag + 1)), m.names[d][tag]});
  Model out = ModelImpl::build(std::move(scaled), m.source);
  // Same numbering: each entity of the copy has its original's tag.
  const ModelImpl& o = ModelImpl::of(out);
  for (int d = 0; d < 4; ++d) {
    GALM_CHECK(o.maps[d].Extent() == m.maps[d].Extent(),
               m.source + ": the scaled model has other entities than the model");
    for (int tag = 0; tag < m.maps[d].Extent(); ++tag)
      GALM_CHECK(o.maps[d].FindIndex(t.ModifiedShape(m.maps[d].FindKey(tag + 1))) == tag + 1,
                 m.source + ": the scaled model numbers its entities otherwise");
  }
  return out;
}

}  // namespace galm::model
