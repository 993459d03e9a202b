// Numbering, adjacency, face uses and their regions, and the radial order of face uses
// around an edge (thesis 3.2.1: radial edge / minimal use).

#include <algorithm>
#include <cmath>
#include <numbers>

#include <BRepBndLib.hxx>
#include <BRepClass3d_SolidClassifier.hxx>
#include <BRepTools.hxx>
#include <BRep_Tool.hxx>
#include <Bnd_Box.hxx>
#include <Precision.hxx>
#include <TopExp.hxx>
#include <TopExp_Explorer.hxx>
#include <TopoDS.hxx>

#include "model/ModelImpl.h"
#include "model/OccConvert.h"

namespace galm::model {

namespace {

constexpr TopAbs_ShapeEnum kTypeOfDim[4] = {TopAbs_VERTEX, TopAbs_EDGE, TopAbs_FACE,
                                            TopAbs_SOLID};

void sortUnique(std::vector<int>& v) {
  std::sort(v.begin(), v.end());
  v.erase(std::unique(v.begin(), v.end()), v.end());
}

// INTERNAL/EXTERNAL stored faces carry no sense of their own; their normal is the surface's.
bool isReversed(TopAbs_Orientation o) { return o == TopAbs_REVERSED; }

}  // namespace

// ---- construction -----------------------------------------------------------------------

Model ModelImpl::build(ConformResult conformed, const std::string& source) {
  auto impl = std::make_unique<ModelImpl>();
  impl->source = source;
  impl->shape = conformed.shape;
  impl->warnings = std::move(conformed.warnings);
  try {
    impl->number();
    impl->buildAdjacency();
    impl->buildUses();
    impl->buildGeometry();
    impl->assignNames(conformed.names);
  } catch (const Standard_Failure& failure) {
    rethrowOcc(failure, source, "building the model topology failed");
  }
  if (impl->maps[3].Extent() == 0) throwInput(source + ": no closed volume");
  return wrap(std::move(impl));
}

// One numbering, taken once from the final shape: TopExp::MapShapes visits sub-shapes in
// the same depth-first order as Gmsh's importShapesNativePointer binds them, so tag + 1 is
// Gmsh's tag for shapes whose faces all lie in solids (checked by the model tests).
void ModelImpl::number() {
  for (int d = 0; d < 4; ++d) TopExp::MapShapes(shape, kTypeOfDim[d], maps[d]);
  for (int d = 0; d < 4; ++d) {
    names[d].assign(maps[d].Extent(), std::string());
    down[d].assign(maps[d].Extent(), {});
    up[d].assign(maps[d].Extent(), {});
  }
}

int ModelImpl::tagOf(int dim, const TopoDS_Shape& s) const { return maps[dim].FindIndex(s) - 1; }

void ModelImpl::check(EntityId e, int dim) const {
  GALM_CHECK(e.dim >= 0 && e.dim <= 3 && (dim < 0 || e.dim == dim) && e.tag >= 0 &&
                 e.tag < maps[e.dim].Extent(),
             source + ": no model entity " + toString(e) +
                 (dim >= 0 ? " of dimension " + std::to_string(dim) : std::string()));
}

const TopoDS_Shape& ModelImpl::shapeOf(EntityId e) const {
  check(e);
  return maps[e.dim].FindKey(e.tag + 1);
}

void ModelImpl::buildAdjacency() {
  // Each level explores only its own children: linear in the size of the shape.
  for (int d = 1; d <= 3; ++d) {
    const TopAbs_ShapeEnum childType = kTypeOfDim[d - 1];
    for (int t = 0; t < maps[d].Extent(); ++t) {
      const TopoDS_Shape& s = maps[d].FindKey(t + 1);
      std::vector<int>& children = down[d][t];
      if (d == 1) {
        TopoDS_Vertex first, last;
        TopExp::Vertices(TopoDS::Edge(s.Oriented(TopAbs_FORWARD)), first, last);
        if (!first.IsNull()) children.push_back(tagOf(0, first));
        if (!last.IsNull() && !last.IsSame(first)) children.push_back(tagOf(0, last));
      } else {
        for (TopExp_Explorer ex(s, childType); ex.More(); ex.Next())
          children.push_back(tagOf(d - 1, ex.Current()));
        sortUnique(children);
      }
      for (int c : children) up[d - 1][c].push_back(t);
    }
  }
  for (int d = 0; d < 3; ++d)
    for (auto& list : up[d]) sortUnique(list);
}

// Face uses (see Model.h): a face appearing in a solid with the orientation stored in the
// face map has its normal pointing out of the solid, so the solid lies on its -1 side; the
// opposite orientation puts the solid on the +1 side; INTERNAL faces have it on both sides.
void ModelImpl::buildUses() {
  faceRegion.assign(maps[2].Extent(), {-1, -1});
  regionInverted.clear();
  for (int r = 0; r < maps[3].Extent(); ++r) {
    const TopoDS_Shape& solid = maps[3].FindKey(r + 1);
    // Solids read from files are trusted to be outward, but an inside-out solid would invert
    // every use; the infinite point being "in" detects it cheaply.
    bool inverted = false;
    {
      BRepClass3d_SolidClassifier classifier(solid);
      classifier.PerformInfinitePoint(Precision::Confusion());
      inverted = classifier.State() == TopAbs_IN;
    }
    regionInverted.push_back(inverted ? 1 : 0);
    for (TopExp_Explorer ex(solid, TopAbs_FACE); ex.More(); ex.Next()) {
      const int f = tagOf(2, ex.Current());
      const TopAbs_Orientation o = ex.Current().Orientation();
      const bool storedReversed = isReversed(maps[2].FindKey(f + 1).Orientation());
      auto bind = [&](int side) {
        int& slot = faceRegion[f][sideIndex(side)];
        if (slot < 0) slot = r;
      };
      if (o == TopAbs_INTERNAL) {
        bind(-1);
        bind(+1);
      } else if (o == TopAbs_FORWARD || o == TopAbs_REVERSED) {
        const bool same = (o == TopAbs_REVERSED) == storedReversed;
        int side = same ? -1 : +1;
        if (inverted) side = -side;
        bind(side);
      }
    }
  }
}

void ModelImpl::buildGeometry() {
  faces.resize(maps[2].Extent());
  for (int f = 0; f < maps[2].Extent(); ++f) {
    const TopoDS_Face& face = TopoDS::Face(maps[2].FindKey(f + 1));
    FaceGeom& g = faces[f];
    g.surface = BRep_Tool::Surface(face);
    g.sign = isReversed(face.Orientation()) ? -1.0 : 1.0;
    BRepTools::UVBounds(face, g.umin, g.umax, g.vmin, g.vmax);
    g.tolerance = storedTolerance(face);
  }
  edges.resize(maps[1].Extent());
  for (int e = 0; e < maps[1].Extent(); ++e) {
    const TopoDS_Edge& edge = TopoDS::Edge(maps[1].FindKey(e + 1));
    EdgeGeom& g = edges[e];
    g.degenerated = BRep_Tool::Degenerated(edge);
    g.curve = BRep_Tool::Curve(edge, g.first, g.last);
    if (g.curve.IsNull()) BRep_Tool::Range(edge, g.first, g.last);
  }
  Bnd_Box b;
  BRepBndLib::Add(shape, b, false);
  // Get() would widen the box by OCCT's gap, an absolute length (Precision::Confusion()
  // at least): the box, and the sizes derived from it, would then not scale with the model.
  b.SetGap(0.0);
  if (!b.IsVoid()) {
    double x0, y0, z0, x1, y1, z1;
    b.Get(x0, y0, z0, x1, y1, z1);
    box.add({x0, y0, z0});
    box.add({x1, y1, z1});
  }
}

// Names given to a solid, face, edge or vertex directly win over names that a compound or
// shell passes down to the solids (or faces) it holds.
void ModelImpl::assignNames(const NameList& list) {
  auto dimOf = [](TopAbs_ShapeEnum t) {
    switch (t) {
      case TopAbs_VERTEX: return 0;
      case TopAbs_EDGE: return 1;
      case TopAbs_FACE: return 2;
      case TopAbs_SOLID: return 3;
      default: return -1;
    }
  };
  for (const NamedShape& n : list) {
    if (n.shape.IsNull()) continue;
    const int d = dimOf(n.shape.ShapeType());
    if (d < 0) continue;
    const int t = tagOf(d, n.shape);
    if (t >= 0 && names[d][t].empty()) names[d][t] = n.name;
  }
  for (const NamedShape& n : list) {
    if (n.shape.IsNull() || dimOf(n.shape.ShapeType()) >= 0) continue;
    // A shell's name ("Closed Shell" in CATIA files) says nothing about its faces; a
    // compound's (a part or a group of surfaces) names what it holds.
    if (n.shape.ShapeType() == TopAbs_SHELL) continue;
    const bool hasSolids = TopExp_Explorer(n.shape, TopAbs_SOLID).More();
    const int d = hasSolids ? 3 : 2;
    for (TopExp_Explorer ex(n.shape, kTypeOfDim[d]); ex.More(); ex.Next()) {
      const int t = tagOf(d, ex.Current());
      if (t >= 0 && names[d][t].empty()) names[d][t] = n.name;
    }
  }
}

// ---- topology queries -------------------------------------------------------------------

const std::vector<int>& Model::boundary(EntityId e) const {
  impl_->check(e);
  return impl_->down[e.dim][e.tag];
}

const std::vector<int>& Model::upward(EntityId e) const {
  impl_->check(e);
  return impl_->up[e.dim][e.tag];
}

std::optional<int> Model::regionOf(FaceUse use) const {
  impl_->check({2, use.face}, 2);
  GALM_CHECK(use.side == 1 || use.side == -1, "face use side must be +1 or -1");
  const int r = impl_->faceRegion[use.face][sideIndex(use.side)];
  if (r < 0) return std::nullopt;
  return r;
}

FaceType Model::faceType(int face) const {
  impl_->check({2, face}, 2);
  const auto [minus, plus] = impl_->faceRegion[face];
  if (minus < 0 && plus < 0) return FaceType::Free;
  if (minus < 0 || plus < 0) return FaceType::Boundary;
  return minus == plus ? FaceType::Embedded : FaceType::Interface;
}

std::vector<int> Model::freeEdges(int face) const {
  impl_->check({2, face}, 2);
  const TopoDS_Face& f = TopoDS::Face(impl_->maps[2].FindKey(face + 1));
  std::vector<int> result;
  for (int e : impl_->down[2][face]) {
    if (impl_->up[1][e].size() != 1) continue;
    const TopoDS_Edge& edge = TopoDS::Edge(impl_->maps[1].FindKey(e + 1));
    // A seam (the face on both sides) or a degenerated edge (a pole) is no free edge.
    if (impl_->edges[e].degenerated || BRep_Tool::IsClosed(edge, f)) continue;
    result.push_back(e);
  }
  return result;
}

std::vector<FaceUse> Model::usesOfRegion(int region) const {
  impl_->check({3, region}, 3);
  std::vector<FaceUse> uses;
  for (int f : impl_->down[3][region])
    for (int side : {-1, +1})
      if (impl_->faceRegion[f][sideIndex(side)] == region) uses.push_back({f, side});
  return uses;
}

// ---- radial order -----------------------------------------------------------------------

namespace {

// One half-plane of a face at the edge: the direction into the face, perpendicular to the
// edge tangent, and the face's (+1) normal there.
struct HalfPlane {
  int face;
  Vec3 dir;
  Vec3 normal;
  double angle = 0;
};

}  // namespace

std::vector<RadialUse> Model::radialUses(int edge) const {
  const ModelImpl& m = *impl_;
  m.check({1, edge}, 1);
  const EdgeGeom& eg = m.edges[edge];
  const TopoDS_Edge& E = TopoDS::Edge(m.maps[1].FindKey(edge + 1));
  // A degenerated edge (a pole) has no tangent and no half-planes around it.
  if (eg.degenerated) return {};
  const double t = 0.5 * (eg.first + eg.last);
  Vec3 tangent = Vec3::UnitX();
  if (!eg.curve.IsNull()) {
    gp_Pnt p;
    gp_Vec d1;
    eg.curve->D1(t, p, d1);
    if (d1.Magnitude() > 0) tangent = occ::toVec(d1).normalized();
  }

  std::vector<HalfPlane> planes;
  try {
    for (int f : m.up[1][edge]) {
      const TopoDS_Face& F = TopoDS::Face(m.maps[2].FindKey(f + 1));
      // Each occurrence of the edge in the face's wires is one half-plane: a seam gives two
      // (the face on both sides), an INTERNAL edge too.
      for (TopExp_Explorer ex(F, TopAbs_EDGE); ex.More(); ex.Next()) {
        if (!ex.Current().IsSame(E)) continue;
        const TopoDS_Edge& occurrence = TopoDS::Edge(ex.Current());
        double f2 = 0, l2 = 0;
        Handle(Geom2d_Curve) pcurve = BRep_Tool::CurveOnSurface(occurrence, F, f2, l2);
        if (pcurve.IsNull()) continue;
        const gp_Pnt2d uv = pcurve->Value(t);
        const Vec3 n = m.faceNormal(f, uv.X(), uv.Y());
        // OCCT's rule: the face lies to the left of its oriented edges seen from the oriented
        // normal, so n x T (T along the edge as it is used in the face) points into the face.
        // Explorer orientations are composed with the face's, like n (stored orientation).
        const TopAbs_Orientation o = occurrence.Orientation();
        Vec3 inward = n.cross(tangent);
        if (inward.norm() < 1e-12) continue;
        inward.normalize();
        if (o == TopAbs_FORWARD) {
          planes.push_back({f, inward, n});
        } else if (o == TopAbs_REVERSED) {
          planes.push_back({f, -inward, n});
        } else if (o == TopAbs_INTERNAL) {
          planes.push_back({f, inward, n});
          planes.push_back({f, -inward, n});
        }
      }
    }
  } catch (const Standard_Failure& failure) {
    rethrowOcc(failure, m.source, "radial order at edge " + std::to_string(edge) + " failed");
  }
  std::vector<RadialUse> result;
  if (planes.empty()) return result;

  // Angles right-handed about the tangent, measured from the first half-plane of the
  // lowest-tagged face (up[1] is sorted), so the order is deterministic.
  const Vec3 e1 = planes.front().dir;
  const Vec3 e2 = tangent.cross(e1);
  for (HalfPlane& h : planes) {
    double a = std::atan2(h.dir.dot(e2), h.dir.dot(e1));
    if (a < 0) a += 2 * std::numbers::pi;
    if (&h == &planes.front() || a >= 2 * std::numbers::pi - 1e-15) a = 0;
    h.angle = a;
  }
  std::stable_sort(planes.begin(), planes.end(),
                   [](const HalfPlane& a, const HalfPlane& b) { return a.angle < b.angle; });
  // For each half-plane: first the use facing the previous wedge (smaller angle), then the
  // use facing the next wedge; so entries 2i+1 and 2i+2 (and last, first) share a wedge.
  for (const HalfPlane& h : planes) {
    const Vec3 ahead = tangent.cross(h.dir);  // direction of increasing angle
    const int frontSide = h.normal.dot(ahead) >= 0 ? +1 : -1;
    result.push_back({FaceUse{h.face, -frontSide}, h.angle});
    result.push_back({FaceUse{h.face, frontSide}, h.angle});
  }
  return result;
}

}  // namespace galm::model
