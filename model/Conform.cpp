// From the shape a file holds to the model's final shape: heal, sew free faces, close shells
// into solids, general fuse of the solids (so touching solids share faces) and faces lying
// inside a solid added to it as INTERNAL faces (embedded faces). Names follow every step
// through the step's history.

#include <algorithm>
#include <memory>

#include <BOPAlgo_Alerts.hxx>
#include <BRepAlgoAPI_BuilderAlgo.hxx>
#include <BRepBndLib.hxx>
#include <BRepBuilderAPI_MakeSolid.hxx>
#include <BRepBuilderAPI_Sewing.hxx>
#include <BRepClass3d_SolidClassifier.hxx>
#include <BRepClass_FaceClassifier.hxx>
#include <BRepTools.hxx>
#include <BRepTools_History.hxx>
#include <BRepTools_ReShape.hxx>
#include <BRep_Builder.hxx>
#include <BRep_Tool.hxx>
#include <Bnd_Box.hxx>
#include <ShapeBuild_ReShape.hxx>
#include <ShapeFix_Shape.hxx>
#include <ShapeFix_Solid.hxx>
#include <TopExp.hxx>
#include <TopExp_Explorer.hxx>
#include <TopTools_IndexedMapOfShape.hxx>
#include <TopTools_ListOfShape.hxx>
#include <TopoDS.hxx>
#include <TopoDS_Compound.hxx>
#include <TopoDS_Shell.hxx>
#include <TopoDS_Solid.hxx>

#include "model/ModelImpl.h"

namespace galm::model {

namespace {

// A named shape replaced by a compound (a face split in two, say) names every piece of the
// same type.
void addRenamed(NameList& out, const TopoDS_Shape& original, const TopoDS_Shape& result,
                const std::string& name) {
  if (result.IsNull()) return;
  if (result.ShapeType() == original.ShapeType() || original.ShapeType() < TopAbs_SOLID) {
    out.push_back({result, name});
    return;
  }
  bool any = false;
  for (TopExp_Explorer ex(result, original.ShapeType()); ex.More(); ex.Next()) {
    out.push_back({ex.Current(), name});
    any = true;
  }
  if (!any) out.push_back({result, name});
}

// ShapeFix records its replacements in a ReShape context; Apply gives the final shape of any
// sub-shape (rebuilding recorded parents such as solids whose faces were fixed).
void remapByContext(NameList& names, const Handle(BRepTools_ReShape)& context) {
  if (context.IsNull()) return;
  NameList out;
  for (const NamedShape& n : names) addRenamed(out, n.shape, context->Apply(n.shape), n.name);
  names = std::move(out);
}

void remapByHistory(NameList& names, const Handle(BRepTools_History)& history) {
  if (history.IsNull()) return;
  NameList out;
  for (const NamedShape& n : names) {
    if (!BRepTools_History::IsSupportedType(n.shape)) {
      out.push_back(n);
      continue;
    }
    const TopTools_ListOfShape& modified = history->Modified(n.shape);
    if (!modified.IsEmpty()) {
      for (const TopoDS_Shape& s : modified) addRenamed(out, n.shape, s, n.name);
    } else if (!history->IsRemoved(n.shape)) {
      out.push_back(n);
    }
  }
  names = std::move(out);
}

void remapBySewing(NameList& names, const BRepBuilderAPI_Sewing& sewer) {
  NameList out;
  for (const NamedShape& n : names) {
    if (sewer.IsModified(n.shape))
      addRenamed(out, n.shape, sewer.Modified(n.shape), n.name);
    else if (sewer.IsModifiedSubShape(n.shape))
      addRenamed(out, n.shape, sewer.ModifiedSubShape(n.shape), n.name);
    else
      out.push_back(n);
  }
  names = std::move(out);
}

double diagonalOf(const TopoDS_Shape& shape) {
  Bnd_Box box;
  BRepBndLib::Add(shape, box, false);
  if (box.IsVoid()) return 0.0;
  return std::sqrt(box.SquareExtent());
}

double maxFaceTolerance(const std::vector<TopoDS_Shape>& shapes) {
  double tol = 0.0;
  for (const TopoDS_Shape& s : shapes)
    for (TopExp_Explorer ex(s, TopAbs_FACE); ex.More(); ex.Next())
      tol = std::max(tol, BRep_Tool::Tolerance(TopoDS::Face(ex.Current())));
  return tol;
}

// The parts of a shape that matter for a volume mesher: solids, shells outside solids and
// faces outside shells. Free wires and vertices are dropped (nothing meshes them).
struct Parts {
  std::vector<TopoDS_Shape> solids, closedShells, openShells, faces;
};

Parts partsOf(const TopoDS_Shape& shape) {
  // Files may list the same sub-shape several times (Gmsh's BREP export puts every solid's
  // shells and faces at the top level too): a shell or face already in a solid, or a face
  // already in a shell, is not loose.
  Parts parts;
  TopTools_IndexedMapOfShape solids, inSolids, shells, inShells;
  for (TopExp_Explorer ex(shape, TopAbs_SOLID); ex.More(); ex.Next()) {
    if (solids.Add(ex.Current()) > int(parts.solids.size())) {
      parts.solids.push_back(ex.Current());
      TopExp::MapShapes(ex.Current(), TopAbs_SHELL, inSolids);
      TopExp::MapShapes(ex.Current(), TopAbs_FACE, inSolids);
    }
  }
  for (TopExp_Explorer ex(shape, TopAbs_SHELL, TopAbs_SOLID); ex.More(); ex.Next()) {
    const TopoDS_Shape& shell = ex.Current();
    if (inSolids.Contains(shell) || shells.Contains(shell)) continue;
    shells.Add(shell);
    TopExp::MapShapes(shell, TopAbs_FACE, inShells);
    if (BRep_Tool::IsClosed(shell))
      parts.closedShells.push_back(shell);
    else
      parts.openShells.push_back(shell);
  }
  TopTools_IndexedMapOfShape faces;
  for (TopExp_Explorer ex(shape, TopAbs_FACE, TopAbs_SHELL); ex.More(); ex.Next()) {
    const TopoDS_Shape& face = ex.Current();
    if (inSolids.Contains(face) || inShells.Contains(face) || faces.Contains(face)) continue;
    faces.Add(face);
    parts.faces.push_back(face);
  }
  return parts;
}

// A closed shell becomes a solid; ShapeFix_Solid orients it so that its volume is positive
// (outward face normals), which the face-use rules rely on.
TopoDS_Shape solidFromShell(const TopoDS_Shape& shell, NameList& names) {
  BRepBuilderAPI_MakeSolid maker(TopoDS::Shell(shell));
  if (!maker.IsDone()) return {};
  ShapeFix_Solid fix(maker.Solid());
  fix.Perform();
  remapByContext(names, fix.Context());
  return fix.Solid();
}

struct SewResult {
  std::unique_ptr<BRepBuilderAPI_Sewing> sewer;
  Parts parts;
  double tolerance = 0;
};

// Sews the loose faces and open shells. If shells stay open at the first tolerance, larger
// ones are tried (IGES gaps are often far above 1e-6 of the model size); the result with
// the most closed shells wins, the smaller tolerance on ties.
SewResult sewLoose(const std::vector<TopoDS_Shape>& loose, double diagonal,
                   const LoadOptions& options) {
  const double faceTol = maxFaceTolerance(loose);
  const bool automatic = options.sewTolerance <= 0.0;
  double tol = automatic ? std::max(1e-6 * diagonal, faceTol) : options.sewTolerance;
  const double maxTol = std::max(tol, 1e-3 * diagonal);
  SewResult best;
  for (int attempt = 0; attempt < 5 && tol <= maxTol * (1 + 1e-12); ++attempt, tol *= 10) {
    auto sewer = std::make_unique<BRepBuilderAPI_Sewing>(tol);
    for (const TopoDS_Shape& s : loose) sewer->Add(s);
    sewer->Perform();
    Parts parts = partsOf(sewer->SewedShape());
    const bool better = !best.sewer || parts.closedShells.size() > best.parts.closedShells.size();
    if (better) best = SewResult{std::move(sewer), std::move(parts), tol};
    if (best.parts.openShells.empty() && best.parts.faces.empty()) break;
  }
  return best;
}

// A point inside a face (the UV centre if it is in, else the first inside point of a grid).
bool pointInsideFace(const TopoDS_Face& face, gp_Pnt& point) {
  double u0, u1, v0, v1;
  BRepTools::UVBounds(face, u0, u1, v0, v1);
  Handle(Geom_Surface) surface = BRep_Tool::Surface(face);
  const double tol = BRep_Tool::Tolerance(face);
  for (int k = 0; k < 50; ++k) {
    // k = 0 is the centre, then a 7x7 grid.
    const double a = k == 0 ? 0.5 : (1 + (k - 1) % 7) / 8.0;
    const double b = k == 0 ? 0.5 : (1 + (k - 1) / 7) / 8.0;
    const gp_Pnt2d uv(u0 + a * (u1 - u0), v0 + b * (v1 - v0));
    BRepClass_FaceClassifier classifier(face, uv, tol);
    if (classifier.State() == TopAbs_IN) {
      point = surface->Value(uv.X(), uv.Y());
      return true;
    }
  }
  return false;
}

// Faces and shells outside every solid but inside one become INTERNAL faces of that solid,
// so that the native shape (which Gmsh meshes) and the face uses agree: both uses of such a
// face bound the solid (an embedded face, Def. 3.4).
TopoDS_Shape embedLooseFaces(const TopoDS_Shape& shape, NameList& names) {
  std::vector<TopoDS_Shape> solids;
  TopTools_IndexedMapOfShape solidFaces;
  for (TopExp_Explorer ex(shape, TopAbs_SOLID); ex.More(); ex.Next()) {
    solids.push_back(ex.Current());
    TopExp::MapShapes(ex.Current(), TopAbs_FACE, solidFaces);
  }
  if (solids.empty()) return shape;
  std::vector<TopoDS_Face> loose;
  TopTools_IndexedMapOfShape seen;
  for (TopExp_Explorer ex(shape, TopAbs_FACE); ex.More(); ex.Next())
    if (!solidFaces.Contains(ex.Current()) && seen.Add(ex.Current()))
      loose.push_back(TopoDS::Face(ex.Current()));
  if (loose.empty()) return shape;

  std::vector<Bnd_Box> boxes(solids.size());
  for (size_t i = 0; i < solids.size(); ++i) BRepBndLib::Add(solids[i], boxes[i], false);
  std::vector<std::vector<TopoDS_Face>> inside(solids.size());
  bool any = false;
  for (const TopoDS_Face& face : loose) {
    gp_Pnt p;
    if (!pointInsideFace(face, p)) continue;
    for (size_t i = 0; i < solids.size(); ++i) {
      if (boxes[i].IsOut(p)) continue;
      BRepClass3d_SolidClassifier classifier(solids[i], p, BRep_Tool::Tolerance(face));
      if (classifier.State() == TopAbs_IN) {
        inside[i].push_back(face);
        any = true;
        break;
      }
    }
  }
  if (!any) return shape;

  Handle(BRepTools_ReShape) reshape = new BRepTools_ReShape;
  BRep_Builder builder;
  for (size_t i = 0; i < solids.size(); ++i) {
    if (inside[i].empty()) continue;
    TopoDS_Solid solid;
    builder.MakeSolid(solid);
    for (TopoDS_Iterator it(solids[i].Oriented(TopAbs_FORWARD)); it.More(); it.Next())
      builder.Add(solid, it.Value());
    TopoDS_Shell shell;
    builder.MakeShell(shell);
    for (const TopoDS_Face& f : inside[i]) builder.Add(shell, f.Oriented(TopAbs_INTERNAL));
    builder.Add(solid, shell.Oriented(TopAbs_INTERNAL));
    reshape->Replace(solids[i].Oriented(TopAbs_FORWARD), solid);
  }
  // The loose copies at the top level are dropped: the faces now live in their solids.
  TopoDS_Compound compound;
  builder.MakeCompound(compound);
  TopTools_IndexedMapOfShape embedded;
  for (const auto& list : inside)
    for (const TopoDS_Face& f : list) embedded.Add(f);
  for (TopoDS_Iterator it(shape); it.More(); it.Next()) {
    const TopoDS_Shape& child = it.Value();
    if (child.ShapeType() == TopAbs_FACE && embedded.Contains(child)) continue;
    builder.Add(compound, reshape->Apply(child));
  }
  remapByContext(names, reshape);
  return compound;
}

bool solidsShareFaces(const std::vector<TopoDS_Shape>& solids) {
  TopTools_IndexedMapOfShape seen;
  for (const TopoDS_Shape& solid : solids) {
    TopTools_IndexedMapOfShape own;
    TopExp::MapShapes(solid, TopAbs_FACE, own);
    for (int i = 1; i <= own.Extent(); ++i)
      if (seen.Contains(own(i))) return true;
    for (int i = 1; i <= own.Extent(); ++i) seen.Add(own(i));
  }
  return false;
}

TopoDS_Shape compoundOf(const std::vector<const std::vector<TopoDS_Shape>*>& lists) {
  BRep_Builder builder;
  TopoDS_Compound compound;
  builder.MakeCompound(compound);
  for (const auto* list : lists)
    for (const TopoDS_Shape& s : *list) builder.Add(compound, s);
  return compound;
}

}  // namespace

ConformResult conformShape(const TopoDS_Shape& input, NameList names, const LoadOptions& options,
                           const std::string& source) {
  TopoDS_Shape shape = input;
  std::string stage = "healing";
  try {
    if (options.heal) {
      ShapeFix_Shape fix(shape);
      fix.Perform();
      shape = fix.Shape();
      remapByContext(names, fix.Context());
    }

    stage = "sewing";
    Parts parts = partsOf(shape);
    std::vector<TopoDS_Shape> solids = parts.solids;
    std::vector<TopoDS_Shape> loose;
    for (const TopoDS_Shape& s : parts.closedShells) {
      TopoDS_Shape solid = solidFromShell(s, names);
      for (TopExp_Explorer ex(solid, TopAbs_SOLID); ex.More(); ex.Next())
        solids.push_back(ex.Current());
    }
    loose.insert(loose.end(), parts.openShells.begin(), parts.openShells.end());
    loose.insert(loose.end(), parts.faces.begin(), parts.faces.end());
    if (options.sew && !loose.empty()) {
      SewResult sewn = sewLoose(loose, diagonalOf(shape), options);
      if (sewn.sewer) {
        remapBySewing(names, *sewn.sewer);
        loose.clear();
        for (const TopoDS_Shape& s : sewn.parts.closedShells) {
          TopoDS_Shape solid = solidFromShell(s, names);
          for (TopExp_Explorer ex(solid, TopAbs_SOLID); ex.More(); ex.Next())
            solids.push_back(ex.Current());
        }
        loose.insert(loose.end(), sewn.parts.openShells.begin(), sewn.parts.openShells.end());
        loose.insert(loose.end(), sewn.parts.faces.begin(), sewn.parts.faces.end());
      }
    }
    if (solids.empty()) {
      size_t nFaces = 0;
      for (const TopoDS_Shape& s : loose)
        for (TopExp_Explorer ex(s, TopAbs_FACE); ex.More(); ex.Next()) ++nFaces;
      throwInput(source + ": no closed volume (" + std::to_string(nFaces) +
                 " loose face(s) that close no shell, even after sewing)");
    }
    shape = compoundOf({&solids, &loose});

    stage = "general fuse";
    // Solids that already share faces come from a tool that made them conformal (a
    // multiblock BREP): fusing them again costs seconds and changes nothing.
    if (options.makeConformal && (solids.size() > 1 || !loose.empty()) &&
        (!loose.empty() || !solidsShareFaces(solids))) {
      BRepAlgoAPI_BuilderAlgo fuse;
      TopTools_ListOfShape arguments;
      for (const TopoDS_Shape& s : solids) arguments.Append(s);
      for (const TopoDS_Shape& s : loose) arguments.Append(s);
      fuse.SetArguments(arguments);
      fuse.SetRunParallel(false);  // deterministic and polite on a shared machine
      fuse.SetNonDestructive(true);
      fuse.Build();
      if (fuse.HasErrors() || fuse.Shape().IsNull())
        throwInput(source + ": general fuse of " + std::to_string(arguments.Size()) +
                   " shapes failed (solids overlap badly or touch within tolerance?)");
      shape = fuse.Shape();
      remapByHistory(names, fuse.History());
    }

    stage = "embedding loose faces";
    shape = embedLooseFaces(shape, names);
  } catch (const Standard_Failure& failure) {
    rethrowOcc(failure, source, stage + " failed");
  }
  return ConformResult{shape, std::move(names), {}};
}

}  // namespace galm::model
