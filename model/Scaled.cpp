// Scaled copies of a model's shape (Scaled.h). BRepBuilderAPI_Transform with a scale
// rebuilds the geometry (a location may not scale), structure for structure, so the copy's
// sub-shapes follow the model's one to one; OCCT transforms each surface's and curve's
// parametrisation with it, and ParametricTransformation says how.

#include <cmath>

#include <BRepBuilderAPI_Transform.hxx>
#include <gp_GTrsf2d.hxx>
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

double normalisingFactor(const Model& model) {
  const double diag = model.boundingBox().diagonal();
  if (!(diag > 0) || !std::isfinite(diag)) return 1.0;
  // A power of two: scaling by it is exact in floating point, so the copy Gmsh meshes has
  // the model's bits with other exponents, and models 2^k apart give Gmsh the same input.
  int exponent = 0;
  std::frexp(diag, &exponent);
  return std::ldexp(1.0, -exponent);
}

struct ScaledShape::Impl {
  TopoDS_Shape copy;                 // empty for factor 1: the model's own shape
  const TopoDS_Shape* shape = nullptr;
  std::vector<gp_GTrsf2d> toModelUv;  // per face: copy (u, v) -> model (u, v)
  std::vector<double> edgeScale;      // per edge: copy t = model t * edgeScale
};

ScaledShape::ScaledShape(const Model& model, double factor)
    : factor_(factor), impl_(std::make_unique<Impl>()) {
  checkFactor(model, factor);
  const ModelImpl& m = ModelImpl::of(model);
  impl_->toModelUv.assign(m.faces.size(), gp_GTrsf2d());
  impl_->edgeScale.assign(m.edges.size(), 1.0);
  if (factor == 1.0) {
    impl_->shape = &m.shape;
    return;
  }
  impl_->copy = transformed(m, factor).Shape();
  impl_->shape = &impl_->copy;
  const gp_Trsf t = scaling(factor);
  for (size_t f = 0; f < m.faces.size(); ++f) {
    gp_GTrsf2d g = m.faces[f].surface->ParametricTransformation(t);
    g.Invert();
    impl_->toModelUv[f] = g;
  }
  for (size_t e = 0; e < m.edges.size(); ++e)
    if (!m.edges[e].curve.IsNull()) impl_->edgeScale[e] = m.edges[e].curve->ParametricTransformation(t);
}

ScaledShape::~ScaledShape() = default;

const void* ScaledShape::nativeShape() const { return impl_->shape; }

Vec2 ScaledShape::modelFaceParam(int face, const Vec2& copyUv) const {
  if (factor_ == 1.0) return copyUv;
  gp_XY xy(copyUv.x(), copyUv.y());
  impl_->toModelUv.at(face).Transforms(xy);
  return Vec2(xy.X(), xy.Y());
}

double ScaledShape::modelEdgeParam(int edge, double copyT) const {
  return factor_ == 1.0 ? copyT : copyT / impl_->edgeScale.at(edge);
}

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
