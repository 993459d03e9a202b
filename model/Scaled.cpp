// A model at another scale (Scaled.h). BRepBuilderAPI_Transform with a scale rebuilds the
// geometry (a location may not scale), structure for structure, so the copy's sub-shapes
// follow the model's one to one.

#include <cmath>

#include <gp_GTrsf2d.hxx>
#include <gp_XY.hxx>

#include <BRepBuilderAPI_Transform.hxx>
#include <BRep_Builder.hxx>
#include <TopoDS.hxx>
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

// OCCT scales the tolerances it reads through BRep_Tool::Tolerance, which raises them to
// Precision::Confusion() (1e-7) at least: a copy at 2^-10 of a part with tolerances of 1e-7
// would keep 1e-7, and would not be the part at another scale (Gmsh's meshes depend on the
// tolerances). The copy stores the part's stored tolerances scaled exactly.
void scaleTolerances(const ModelImpl& m, const BRepBuilderAPI_Transform& t, double factor) {
  BRep_Builder builder;
  for (int tag = 0; tag < m.maps[0].Extent(); ++tag) {
    const TopoDS_Vertex& v = TopoDS::Vertex(m.maps[0].FindKey(tag + 1));
    builder.UpdateVertex(TopoDS::Vertex(t.ModifiedShape(v)), factor * storedTolerance(v));
  }
  for (int tag = 0; tag < m.maps[1].Extent(); ++tag) {
    const TopoDS_Edge& e = TopoDS::Edge(m.maps[1].FindKey(tag + 1));
    builder.UpdateEdge(TopoDS::Edge(t.ModifiedShape(e)), factor * storedTolerance(e));
  }
  for (int tag = 0; tag < m.maps[2].Extent(); ++tag) {
    const TopoDS_Face& f = TopoDS::Face(m.maps[2].FindKey(tag + 1));
    builder.UpdateFace(TopoDS::Face(t.ModifiedShape(f)), factor * storedTolerance(f));
  }
}

}  // namespace

Model scaledModel(const Model& model, double factor) {
  checkFactor(model, factor);
  const ModelImpl& m = ModelImpl::of(model);
  BRepBuilderAPI_Transform t = transformed(m, factor);
  try {
    scaleTolerances(m, t, factor);
  } catch (const Standard_Failure& failure) {
    rethrowOcc(failure, m.source, "scaling the model's tolerances failed");
  }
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

Vec2 unscaledParam(const Model& scaled, EntityId e, const Vec2& param, double factor) {
  if (factor == 1.0) return param;
  const ModelImpl& m = ModelImpl::of(scaled);
  const gp_Trsf back = scaling(1.0 / factor);
  try {
    if (e.dim == 1) {
      const Handle(Geom_Curve)& c = m.edges[e.tag].curve;
      return c.IsNull() ? param : Vec2(c->TransformedParameter(param.x(), back), 0.0);
    }
    if (e.dim == 2) {
      gp_XY uv(param.x(), param.y());
      m.faces[e.tag].surface->ParametricTransformation(back).Transforms(uv);
      return Vec2(uv.X(), uv.Y());
    }
  } catch (const Standard_Failure& failure) {
    rethrowOcc(failure, m.source, "mapping parameters of " + toString(e) + " back to the model's scale");
  }
  return param;
}

}  // namespace galm::model
