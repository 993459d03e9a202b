// Geometry queries. Evaluations go to the located Geom_Surface / Geom_Curve prepared in
// build() (thread-safe); anything with internal caches (adaptors, projectors, classifiers)
// is a local object per call, so const queries may run concurrently.

#include <algorithm>
#include <cmath>
#include <limits>

#include <BRepBndLib.hxx>
#include <BRepClass3d_SolidClassifier.hxx>
#include <BRepGProp.hxx>
#include <BRep_TEdge.hxx>
#include <BRep_TFace.hxx>
#include <BRep_TVertex.hxx>
#include <BRep_Tool.hxx>
#include <Bnd_Box.hxx>
#include <GProp_GProps.hxx>
#include <GeomAPI_ProjectPointOnCurve.hxx>
#include <GeomLProp_SLProps.hxx>
#include <Geom2d_Curve.hxx>
#include <ShapeAnalysis_Surface.hxx>
#include <TopExp.hxx>
#include <TopExp_Explorer.hxx>
#include <TopoDS.hxx>

#include "model/ModelImpl.h"
#include "model/OccConvert.h"

namespace galm::model {

using occ::toPnt;
using occ::toVec;

Vec3 ModelImpl::faceNormal(int face, double u, double v) const {
  const FaceGeom& g = faces[face];
  gp_Pnt p;
  gp_Vec du, dv;
  g.surface->D1(u, v, p, du, dv);
  Vec3 n = toVec(du.Crossed(dv));
  // Relative to the derivatives' own size (a length per parameter unit), so that a model
  // and its scaled copy find the same points singular.
  const double scale = du.Magnitude() + dv.Magnitude();
  if (n.norm() < 1e-14 * scale * scale) {
    // Singular point (a pole or an apex): the normal of a point a little toward the face's
    // middle is the limit that a mesh there needs.
    const double uc = 0.5 * (g.umin + g.umax), vc = 0.5 * (g.vmin + g.vmax);
    g.surface->D1(u + 1e-6 * (uc - u), v + 1e-6 * (vc - v), p, du, dv);
    n = toVec(du.Crossed(dv));
  }
  const double len = n.norm();
  return len > 0 ? Vec3(g.sign * n / len) : Vec3::Zero();
}

Vec2 ModelImpl::wrapUV(int face, const Vec2& uv) const {
  const FaceGeom& g = faces[face];
  Vec2 r = uv;
  const double lo[2] = {g.umin, g.vmin}, hi[2] = {g.umax, g.vmax};
  const bool periodic[2] = {g.surface->IsUPeriodic(), g.surface->IsVPeriodic()};
  for (int k = 0; k < 2; ++k) {
    if (!periodic[k]) continue;
    const double period = k == 0 ? g.surface->UPeriod() : g.surface->VPeriod();
    if (period <= 0) continue;
    const double eps = 1e-9 * period;
    if (r[k] < lo[k] - eps || r[k] > hi[k] + eps) {
      r[k] = lo[k] + std::fmod(r[k] - lo[k], period);
      if (r[k] < lo[k] - eps) r[k] += period;
    }
  }
  return r;
}

Vec3 Model::vertexPoint(int vertex) const {
  impl_->check({0, vertex}, 0);
  return toVec(BRep_Tool::Pnt(TopoDS::Vertex(impl_->maps[0].FindKey(vertex + 1))));
}

Vec3 Model::edgePoint(int edge, double t) const {
  impl_->check({1, edge}, 1);
  const EdgeGeom& g = impl_->edges[edge];
  if (g.curve.IsNull()) return vertexPoint(impl_->down[1][edge].front());
  return toVec(g.curve->Value(t));
}

Vec3 Model::edgeTangent(int edge, double t) const {
  impl_->check({1, edge}, 1);
  const EdgeGeom& g = impl_->edges[edge];
  if (g.curve.IsNull()) return Vec3::Zero();
  gp_Pnt p;
  gp_Vec d1;
  g.curve->D1(t, p, d1);
  if (d1.Magnitude() < 1e-300) {
    gp_Vec d2;
    g.curve->D2(t, p, d1, d2);
    d1 = d2;
  }
  const Vec3 v = toVec(d1);
  return v.norm() > 0 ? Vec3(v.normalized()) : Vec3::Zero();
}

Vec3 Model::facePoint(int face, const Vec2& uv) const {
  impl_->check({2, face}, 2);
  return toVec(impl_->faces[face].surface->Value(uv.x(), uv.y()));
}

Vec3 Model::normal(FaceUse use, const Vec2& uv) const {
  impl_->check({2, use.face}, 2);
  GALM_CHECK(use.side == 1 || use.side == -1, "face use side must be +1 or -1");
  return double(use.side) * impl_->faceNormal(use.face, uv.x(), uv.y());
}

bool Model::faceContains(int face, const Vec2& uv) const {
  impl_->check({2, face}, 2);
  const Vec2 w = impl_->wrapUV(face, uv);
  try {
    // BRepTopAdaptor_FClass2d (what OCCT's Boolean operations use) classifies against a
    // polygonal image of the wires in (u, v): BRepClass_FaceClassifier's ray casting misreads
    // whole lines of interior points on some BSpline faces (wing_fuselage.step).
    const FaceGeom& g = impl_->faces[face];
    std::call_once(*g.classifierOnce, [&] {
      g.classifier = std::make_shared<BRepTopAdaptor_FClass2d>(
          TopoDS::Face(impl_->maps[2].FindKey(face + 1)), g.tolerance);
    });
    const TopAbs_State state = g.classifier->Perform(occ::toPnt2d(w));
    return state == TopAbs_IN || state == TopAbs_ON;
  } catch (const Standard_Failure& failure) {
    rethrowOcc(failure, impl_->source, "classifying a point on face " + std::to_string(face));
  }
}

ClosestPoint Model::closestPointOnEdge(int edge, const Vec3& p) const {
  impl_->check({1, edge}, 1);
  const EdgeGeom& g = impl_->edges[edge];
  ClosestPoint best;
  best.distance = std::numeric_limits<double>::infinity();
  auto consider = [&](double t) {
    const Vec3 q = edgePoint(edge, t);
    const double d = (q - p).norm();
    if (d < best.distance) best = ClosestPoint{q, Vec2(t, 0.0), d};
  };
  // The end points cover projections that fall outside the edge's range.
  consider(g.first);
  consider(g.last);
  if (g.curve.IsNull()) return best;
  try {
    GeomAPI_ProjectPointOnCurve projector(toPnt(p), g.curve, g.first, g.last);
    for (int i = 1; i <= projector.NbPoints(); ++i) consider(projector.Parameter(i));
  } catch (const Standard_Failure& failure) {
    rethrowOcc(failure, impl_->source, "projecting onto edge " + std::to_string(edge));
  }
  return best;
}

ClosestPoint Model::closestPointOnFace(int face, const Vec3& p,
                                       const std::optional<Vec2>& guess) const {
  impl_->check({2, face}, 2);
  const ModelImpl& m = *impl_;
  const FaceGeom& g = m.faces[face];
  const TopoDS_Face& F = TopoDS::Face(m.maps[2].FindKey(face + 1));
  try {
    // ShapeAnalysis_Surface is robust at singularities and fast with a previous guess.
    ShapeAnalysis_Surface analysis(g.surface);
    const double precision = std::max(g.tolerance, 1e-9 * m.box.diagonal());
    const gp_Pnt P = toPnt(p);
    gp_Pnt2d uv = guess ? analysis.NextValueOfUV(occ::toPnt2d(*guess), P, precision)
                        : analysis.ValueOfUV(P, precision);
    const Vec2 w = m.wrapUV(face, toVec(uv));
    if (faceContains(face, w)) {
      const Vec3 q = toVec(g.surface->Value(w.x(), w.y()));
      return ClosestPoint{q, w, (q - p).norm()};
    }
    // The projection left the trimmed face: the closest point lies on its boundary.
    ClosestPoint best;
    best.distance = std::numeric_limits<double>::infinity();
    for (TopExp_Explorer ex(F, TopAbs_EDGE); ex.More(); ex.Next()) {
      const int e = m.tagOf(1, ex.Current());
      if (e < 0) continue;
      const ClosestPoint onEdge = closestPointOnEdge(e, p);
      if (onEdge.distance >= best.distance) continue;
      double f2 = 0, l2 = 0;
      Handle(Geom2d_Curve) pcurve = BRep_Tool::CurveOnSurface(TopoDS::Edge(ex.Current()), F, f2, l2);
      if (pcurve.IsNull()) continue;
      const Vec2 param = toVec(pcurve->Value(onEdge.param.x()));
      best = ClosestPoint{onEdge.point, param, onEdge.distance};
    }
    if (std::isfinite(best.distance)) return best;
    const Vec3 q = toVec(g.surface->Value(w.x(), w.y()));
    return ClosestPoint{q, w, (q - p).norm()};
  } catch (const Standard_Failure& failure) {
    rethrowOcc(failure, m.source, "projecting onto face " + std::to_string(face));
  }
}

ParamRange Model::paramRange(EntityId e) const {
  impl_->check(e);
  ParamRange range;
  if (e.dim == 2) {
    const FaceGeom& g = impl_->faces[e.tag];
    range.lo = {g.umin, g.vmin};
    range.hi = {g.umax, g.vmax};
    // Periodicity of the surface (as Gmsh reports it): parameters may wrap by a period.
    range.periodic = {bool(g.surface->IsUPeriodic()), bool(g.surface->IsVPeriodic())};
    range.period = {range.periodic[0] ? g.surface->UPeriod() : 0.0,
                    range.periodic[1] ? g.surface->VPeriod() : 0.0};
  } else if (e.dim == 1) {
    const EdgeGeom& g = impl_->edges[e.tag];
    range.lo = {g.first, 0.0};
    range.hi = {g.last, 0.0};
    // An edge is periodic only if it is closed and runs over a periodic curve (a circle).
    const bool closed = impl_->down[1][e.tag].size() == 1 && !g.degenerated;
    if (closed && !g.curve.IsNull() && g.curve->IsPeriodic()) {
      range.periodic[0] = true;
      range.period[0] = g.curve->Period();
    }
  } else {
    GALM_CHECK(false, "paramRange of " + toString(e) + ": only faces and edges have parameters");
  }
  return range;
}

Curvature Model::curvature(int face, const Vec2& uv) const {
  impl_->check({2, face}, 2);
  const FaceGeom& g = impl_->faces[face];
  Curvature c;
  try {
    GeomLProp_SLProps props(g.surface, uv.x(), uv.y(), 2, 1e-9);
    if (!props.IsCurvatureDefined()) return c;
    // OCCT's signs follow dS/du x dS/dv; the face's +1 normal may be the opposite.
    double kmin = props.MinCurvature(), kmax = props.MaxCurvature();
    Vec3 dmin = Vec3::Zero(), dmax = Vec3::Zero();
    if (!props.IsUmbilic()) {
      gp_Dir dirMax, dirMin;
      props.CurvatureDirections(dirMax, dirMin);
      dmax = toVec(dirMax.XYZ());
      dmin = toVec(dirMin.XYZ());
    }
    if (g.sign < 0) {
      std::swap(kmin, kmax);
      kmin = -kmin;
      kmax = -kmax;
      std::swap(dmin, dmax);
    }
    c.kmin = kmin;
    c.kmax = kmax;
    c.dirMin = dmin;
    c.dirMax = dmax;
  } catch (const Standard_Failure& failure) {
    rethrowOcc(failure, impl_->source, "curvature on face " + std::to_string(face));
  }
  return c;
}

double storedTolerance(const TopoDS_Shape& s) {
  if (s.IsNull()) return 0.0;
  switch (s.ShapeType()) {
    case TopAbs_VERTEX: return Handle(BRep_TVertex)::DownCast(s.TShape())->Tolerance();
    case TopAbs_EDGE: return Handle(BRep_TEdge)::DownCast(s.TShape())->Tolerance();
    case TopAbs_FACE: return Handle(BRep_TFace)::DownCast(s.TShape())->Tolerance();
    default: return 0.0;
  }
}

double Model::tolerance(EntityId e) const {
  const TopoDS_Shape& s = impl_->shapeOf(e);
  switch (e.dim) {
    case 0:
    case 1: return storedTolerance(s);
    case 2: return impl_->faces[e.tag].tolerance;
    default: {
      double tol = 0;
      for (int f : impl_->down[3][e.tag]) tol = std::max(tol, impl_->faces[f].tolerance);
      return tol;
    }
  }
}

Box Model::boundingBox(EntityId e) const {
  if (!e.valid()) return impl_->box;
  const TopoDS_Shape& s = impl_->shapeOf(e);
  Box box;
  try {
    Bnd_Box b;
    BRepBndLib::AddOptimal(s, b, false, false);
    if (b.IsVoid()) return box;
    double x0, y0, z0, x1, y1, z1;
    b.Get(x0, y0, z0, x1, y1, z1);
    box.add({x0, y0, z0});
    box.add({x1, y1, z1});
  } catch (const Standard_Failure& failure) {
    rethrowOcc(failure, impl_->source, "bounding box of " + toString(e));
  }
  return box;
}

double Model::measure(EntityId e) const {
  const TopoDS_Shape& s = impl_->shapeOf(e);
  try {
    GProp_GProps props;
    switch (e.dim) {
      case 0: return 0.0;
      case 1:
        if (impl_->edges[e.tag].degenerated) return 0.0;
        BRepGProp::LinearProperties(s, props);
        return props.Mass();
      case 2: BRepGProp::SurfaceProperties(s, props); return props.Mass();
      default:
        BRepGProp::VolumeProperties(s, props);
        return impl_->regionInverted[e.tag] ? -props.Mass() : props.Mass();
    }
  } catch (const Standard_Failure& failure) {
    rethrowOcc(failure, impl_->source, "measure of " + toString(e));
  }
}

bool Model::regionContains(int region, const Vec3& p) const {
  impl_->check({3, region}, 3);
  try {
    const double tol = 1e-9 * impl_->box.diagonal();
    BRepClass3d_SolidClassifier classifier(impl_->maps[3].FindKey(region + 1), toPnt(p), tol);
    const TopAbs_State state = classifier.State();
    return impl_->regionInverted[region] ? state == TopAbs_OUT : state == TopAbs_IN;
  } catch (const Standard_Failure& failure) {
    rethrowOcc(failure, impl_->source, "classifying a point in region " + std::to_string(region));
  }
}

}  // namespace galm::model
