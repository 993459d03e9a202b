// A model cut by ruled faces inside its regions (the thin-section method's thin bodies cut
// out of thick regions), with the map back to the original entities.

#include "model/Split.h"

#include <algorithm>
#include <memory>
#include <optional>

#include <BRepAlgoAPI_Splitter.hxx>
#include <BRepBuilderAPI_MakeEdge.hxx>
#include <GeomAPI_PointsToBSpline.hxx>
#include <Geom_BSplineCurve.hxx>
#include <TColgp_Array1OfPnt.hxx>
#include <BRepFill.hxx>
#include <BRepTools.hxx>
#include <BRep_Tool.hxx>
#include <Geom_Surface.hxx>
#include <Standard_Failure.hxx>
#include <TopExp.hxx>
#include <TopTools_ListOfShape.hxx>
#include <TopoDS.hxx>
#include <TopoDS_Edge.hxx>
#include <TopoDS_Face.hxx>
#include <TopoDS_Vertex.hxx>

#include "common/Error.h"
#include "model/ModelImpl.h"

namespace galm::model {

namespace {

// The length of the ruling at one end of a ruled face (S(u, v) with v across): short where
// the rulings join matching ends, long where the face is twisted.
double endRuling(const TopoDS_Face& f) {
  double u0, u1, v0, v1;
  BRepTools::UVBounds(f, u0, u1, v0, v1);
  const Handle(Geom_Surface) s = BRep_Tool::Surface(f);
  return s->Value(u0, v0).Distance(s->Value(u0, v1)) + s->Value(u1, v0).Distance(s->Value(u1, v1));
}

// An edge through points (a straight segment through two, else an interpolating B-spline).
TopoDS_Edge curveThrough(const std::vector<Vec3>& all) {
  // Points closer than a thousandth of the curve's span to the one before are dropped.
  double span = 0;
  for (const Vec3& p : all) span = std::max(span, (p - all.front()).norm());
  std::vector<Vec3> points;
  for (const Vec3& p : all)
    if (points.empty() || (p - points.back()).norm() > 1e-3 * span) points.push_back(p);
  if (points.size() < 2) throwMeshing("the image of the edge is a point");
  if (points.size() == 2)
    return BRepBuilderAPI_MakeEdge(gp_Pnt(points[0].x(), points[0].y(), points[0].z()),
                                   gp_Pnt(points[1].x(), points[1].y(), points[1].z())).Edge();
  TColgp_Array1OfPnt pts(1, int(points.size()));
  for (size_t i = 0; i < points.size(); ++i)
    pts.SetValue(int(i) + 1, gp_Pnt(points[i].x(), points[i].y(), points[i].z()));
  GeomAPI_PointsToBSpline fit(pts, 1, 3, GeomAbs_C2, 1e-7 * (points.front() - points.back()).norm());
  return BRepBuilderAPI_MakeEdge(fit.Curve()).Edge();
}

// The ruled face between edges a and b, with the rulings joining their matching ends (a
// twisted ruled face would cross itself). BRepFill::Face follows the edges' curves, which
// may run either way: of the two faces, the one with the shorter end rulings.
TopoDS_Face ruledFace(const TopoDS_Edge& a, const TopoDS_Edge& b) {
  TopoDS_Face face = BRepFill::Face(a, b);
  TopoDS_Edge other = b;
  other.Reverse();
  const TopoDS_Face flipped = BRepFill::Face(a, other);
  if (!flipped.IsNull() && (face.IsNull() || endRuling(flipped) < endRuling(face))) face = flipped;
  return face;
}

}  // namespace

SplitModel splitByRuledFaces(const Model& model, const std::vector<RuledCut>& cuts) {
  const ModelImpl& impl = ModelImpl::of(model);
  const std::string source = model.sourceName();
  auto pairText = [](int a, int b) {
    return "edge " + std::to_string(a) + (b >= 0 ? " and edge " + std::to_string(b) : " and its image");
  };
  std::vector<std::string> skipped;
  std::vector<TopoDS_Face> faces;  // the ruled faces that could be made
  std::vector<int> cutOf;          // their cut's index
  for (size_t i = 0; i < cuts.size(); ++i) {
    const int a = cuts[i].edge, b = cuts[i].oppositeEdge;
    // A cut that cannot be made is skipped (its wall is then not closed off, and stays).
    TopoDS_Face face;
    try {
      face = ruledFace(TopoDS::Edge(impl.shapeOf({1, a})),
                       b >= 0 ? TopoDS::Edge(impl.shapeOf({1, b})) : curveThrough(cuts[i].oppositePoints));
    } catch (const Standard_Failure& f) {
      skipped.push_back("no ruled face between model " + pairText(a, b) + ": " +
                        (f.GetMessageString() ? f.GetMessageString() : "OCCT failure"));
      continue;
    } catch (const Error& e) {
      skipped.push_back("no ruled face between model " + pairText(a, b) + ": " + e.what());
      continue;
    }
    if (face.IsNull()) {
      skipped.push_back("no ruled face between model " + pairText(a, b));
      continue;
    }
    faces.push_back(face);
    cutOf.push_back(int(i));
  }
  // Split; a ruled face that separates no two regions (a wall whose outline the cuts do not
  // close) would stay inside its region as an embedded face: it is dropped and the split
  // made again without it.
  std::unique_ptr<BRepAlgoAPI_Splitter> splitter;
  std::optional<Model> made;
  for (int attempt = 0; attempt < 4; ++attempt) {
    if (faces.empty()) break;
    splitter = std::make_unique<BRepAlgoAPI_Splitter>();
    TopoDS_Shape shape;
    try {
      TopTools_ListOfShape arguments, tools;
      arguments.Append(impl.shape);
      for (const TopoDS_Face& f : faces) tools.Append(f);
      splitter->SetArguments(arguments);
      splitter->SetTools(tools);
      splitter->Build();
      if (!splitter->IsDone()) throwMeshing(source + ": cutting the thin walls out of their regions failed");
      shape = splitter->Shape();
    } catch (const Standard_Failure& f) {
      throwMeshing(source + ": cutting the thin walls out of their regions failed: " +
                   (f.GetMessageString() ? f.GetMessageString() : "OCCT failure"));
    }
    made.emplace(ModelImpl::build(ConformResult{shape, {}, {}}, source));
    const ModelImpl& trial = ModelImpl::of(*made);
    std::vector<TopoDS_Face> kept;
    std::vector<int> keptCut;
    for (size_t i = 0; i < faces.size(); ++i) {
      TopTools_ListOfShape pieces = splitter->Modified(faces[i]);
      if (pieces.IsEmpty()) pieces.Append(faces[i]);
      bool separates = true;
      for (const TopoDS_Shape& p : pieces) {
        const int f = trial.tagOf(2, p);
        if (f < 0) continue;
        const auto below = made->regionOf({f, -1}), above = made->regionOf({f, +1});
        separates = separates && below && above && *below != *above;
      }
      if (separates) {
        kept.push_back(faces[i]);
        keptCut.push_back(cutOf[i]);
      } else {
        skipped.push_back("the ruled face at model edge " + std::to_string(cuts[size_t(cutOf[i])].edge) +
                          " closes off no part (the wall's other cuts are missing)");
      }
    }
    if (kept.size() == faces.size()) break;
    faces = std::move(kept);
    cutOf = std::move(keptCut);
    made.reset();
  }
  if (!made || made->count(3) <= model.count(3))
    throwMeshing(source + ": the " + std::to_string(cuts.size()) + " cuts at the thin walls' ends (model edges " + [&] {
      std::string s;
      for (size_t i = 0; i < cuts.size() && i < 8; ++i) s += (i ? ", " : "") + std::to_string(cuts[i].edge);
      return s + (cuts.size() > 8 ? ", ..." : "");
    }() + ") close off no part of a region: the walls' outlines are not closed by them");
  SplitModel out{std::move(*made), {}, 0, std::move(skipped)};
  const ModelImpl& cut = ModelImpl::of(out.model);
  BRepAlgoAPI_Splitter& splitterRef = *splitter;
  for (int d = 0; d <= 3; ++d) out.origin[d].assign(size_t(out.model.count(d)), EntityId{});
  // Entities of the model and their pieces, by the splitter's history.
  for (int d = 0; d <= 3; ++d)
    for (int t = 0; t < model.count(d); ++t) {
      const TopoDS_Shape& s = impl.shapeOf({d, t});
      const TopTools_ListOfShape& pieces = splitterRef.Modified(s);
      if (pieces.IsEmpty()) {
        const int here = splitterRef.IsDeleted(s) ? -1 : cut.tagOf(d, s);
        if (here >= 0) out.origin[d][size_t(here)] = EntityId{d, t};
        continue;
      }
      for (const TopoDS_Shape& p : pieces) {
        const int here = cut.tagOf(d, p);
        if (here >= 0) out.origin[d][size_t(here)] = EntityId{d, t};
      }
    }
  for (int r = 0; r < out.model.count(3); ++r)
    if (!out.origin[3][size_t(r)].valid())
      throwMeshing(source + ": region " + std::to_string(r) + " of the cut model comes from no region");
  // New faces are the cut faces: inside the region on either side.
  for (int f = 0; f < out.model.count(2); ++f) {
    if (out.origin[2][size_t(f)].valid()) continue;
    ++out.cutFaces;
    for (int side : {-1, +1})
      if (auto r = out.model.regionOf({f, side})) out.origin[2][size_t(f)] = out.origin[3][size_t(*r)];
  }
  // New edges and vertices lie on the lowest original entity of the entities around them.
  auto lowest = [&](int dim, int tag) {
    EntityId best{};
    for (int u : out.model.upward({dim, tag})) {
      const EntityId o = out.origin[size_t(dim + 1)][size_t(u)];
      if (o.valid() && (!best.valid() || o.dim < best.dim)) best = o;
    }
    // A new edge between pieces of one original edge's faces lies on an original face, a
    // new vertex on a piece of an original edge on that edge: one dimension up at most.
    return best;
  };
  for (int e = 0; e < out.model.count(1); ++e)
    if (!out.origin[1][size_t(e)].valid()) out.origin[1][size_t(e)] = lowest(1, e);
  for (int v = 0; v < out.model.count(0); ++v)
    if (!out.origin[0][size_t(v)].valid()) out.origin[0][size_t(v)] = lowest(0, v);
  return out;
}

}  // namespace galm::model
