// Small models built in code, and writers of the model's shape (BREP, STEP with names).
// Writers write to a temporary file beside the target and rename it, so that a failed run
// leaves no partial output.

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <string>
#include <utility>
#include <vector>

#include <BRepAlgoAPI_BuilderAlgo.hxx>
#include <BRepAlgoAPI_Common.hxx>
#include <BRepAlgoAPI_Cut.hxx>
#include <BRepAlgoAPI_Fuse.hxx>
#include <ShapeUpgrade_UnifySameDomain.hxx>
#include <BRepAlgoAPI_Splitter.hxx>
#include <BRepBuilderAPI_MakeEdge.hxx>
#include <TopTools_ListOfShape.hxx>
#include <BRepBuilderAPI_MakeFace.hxx>
#include <BRepBuilderAPI_MakePolygon.hxx>
#include <BRepBuilderAPI_MakeWire.hxx>
#include <GC_MakeArcOfCircle.hxx>
#include <Geom_TrimmedCurve.hxx>
#include <BRepPrimAPI_MakeBox.hxx>
#include <BRepPrimAPI_MakePrism.hxx>
#include <GeomAPI_PointsToBSpline.hxx>
#include <Geom_BSplineCurve.hxx>
#include <TColgp_Array1OfPnt.hxx>
#include <BRepPrimAPI_MakeCylinder.hxx>
#include <BRepPrimAPI_MakeSphere.hxx>
#include <BRepTools.hxx>
#include <BRep_Builder.hxx>
#include <IFSelect_ReturnStatus.hxx>
#include <Interface_Static.hxx>
#include <STEPCAFControl_Writer.hxx>
#include <STEPControl_StepModelType.hxx>
#include <TDF_Label.hxx>
#include <TDF_LabelSequence.hxx>
#include <TDataStd_Name.hxx>
#include <TDocStd_Document.hxx>
#include <TopExp_Explorer.hxx>
#include <TopoDS.hxx>
#include <TopoDS_Compound.hxx>
#include <XCAFApp_Application.hxx>
#include <XCAFDoc_DocumentTool.hxx>
#include <XCAFDoc_ShapeTool.hxx>

#include "model/Construct.h"
#include "model/ModelImpl.h"
#include "model/OccConvert.h"

namespace galm::model {

namespace {

Model wrapShape(const TopoDS_Shape& shape, const std::string& name) {
  LoadOptions options;
  options.heal = false;  // primitives are valid; healing would only cost time
  return Model::fromNativeShape(&shape, options, name);
}

// Writes via `write(tmp)` then renames tmp to path.
template <class Write>
void writeAtomically(const std::string& path, const char* what, Write write) {
  const std::string tmp = path + ".tmp";
  bool ok = false;
  try {
    ok = write(tmp);
  } catch (const Standard_Failure& failure) {
    std::remove(tmp.c_str());
    rethrowOcc(failure, path, std::string("writing ") + what + " failed");
  }
  std::error_code ec;
  if (ok) std::filesystem::rename(tmp, path, ec);
  if (!ok || ec) {
    std::remove(tmp.c_str());
    throwInput(path + ": cannot write " + what + " file");
  }
}

}  // namespace

Model makeBox(const Vec3& lo, const Vec3& hi) {
  try {
    return wrapShape(BRepPrimAPI_MakeBox(occ::toPnt(lo), occ::toPnt(hi)).Shape(), "box");
  } catch (const Standard_Failure& failure) {
    rethrowOcc(failure, "box", "making the box failed");
  }
}

Model makeTwoBoxes() {
  TopoDS_Compound compound;
  try {
    BRep_Builder builder;
    builder.MakeCompound(compound);
    builder.Add(compound, BRepPrimAPI_MakeBox(gp_Pnt(0, 0, 0), gp_Pnt(1, 1, 1)).Shape());
    builder.Add(compound, BRepPrimAPI_MakeBox(gp_Pnt(1, 0, 0), gp_Pnt(2, 1, 1)).Shape());
  } catch (const Standard_Failure& failure) {
    rethrowOcc(failure, "two boxes", "making the boxes failed");
  }
  // Model construction runs the general fuse, which merges the two faces at x = 1.
  return wrapShape(compound, "two boxes");
}

Model makeStackedBoxes(const Vec3& lo, const Vec3& hi, double zSplit) {
  if (!(zSplit > lo.z() && zSplit < hi.z())) throwInput("stacked boxes: the split must lie inside the box");
  TopoDS_Compound compound;
  try {
    BRep_Builder builder;
    builder.MakeCompound(compound);
    builder.Add(compound, BRepPrimAPI_MakeBox(occ::toPnt(lo), gp_Pnt(hi.x(), hi.y(), zSplit)).Shape());
    builder.Add(compound, BRepPrimAPI_MakeBox(gp_Pnt(lo.x(), lo.y(), zSplit), occ::toPnt(hi)).Shape());
  } catch (const Standard_Failure& failure) {
    rethrowOcc(failure, "stacked boxes", "making the boxes failed");
  }
  // Model construction runs the general fuse, which merges the two faces at z = zSplit.
  return wrapShape(compound, "stacked boxes");
}

namespace {

// The boxes (lower and upper corners) with a vertical cylinder of `radius` through the
// centre cut out of each, as one compound (the regions of a body cut by block interfaces).
Model cylinderThroughBoxes(double radius, double halfWidth,
                           const std::vector<std::pair<gp_Pnt, gp_Pnt>>& boxes, const std::string& name) {
  if (!(radius > 0) || !(radius < 0.8 * halfWidth))
    throwInput(name + ": need 0 < radius < 0.8 half-width");
  TopoDS_Compound compound;
  try {
    const double h = halfWidth;
    const TopoDS_Shape cylinder =
        BRepPrimAPI_MakeCylinder(gp_Ax2(gp_Pnt(0, 0, -2 * h), gp_Dir(0, 0, 1)), radius, 4 * h).Shape();
    BRep_Builder builder;
    builder.MakeCompound(compound);
    for (const auto& [lo, hi] : boxes) {
      BRepAlgoAPI_Cut cut(BRepPrimAPI_MakeBox(lo, hi).Shape(), cylinder);
      if (!cut.IsDone()) throwInput(name + ": the boolean cut failed");
      builder.Add(compound, cut.Shape());
    }
  } catch (const Standard_Failure& failure) {
    rethrowOcc(failure, name, "making the shape failed");
  }
  // Model construction runs the general fuse, which merges the boxes' shared faces.
  return wrapShape(compound, name);
}

}  // namespace

Model makeCylinderThroughStackedBoxes(double radius, double halfWidth) {
  const double h = halfWidth;
  return cylinderThroughBoxes(radius, h, {{gp_Pnt(-h, -h, -h), gp_Pnt(h, h, 0)}, {gp_Pnt(-h, -h, 0), gp_Pnt(h, h, h)}},
                              "cylinder through stacked boxes");
}

Model makeCylinderThroughBoxGrid(double radius, double halfWidth) {
  const double h = halfWidth;
  std::vector<std::pair<gp_Pnt, gp_Pnt>> boxes;
  for (const auto& [xlo, xhi] : {std::pair{-h, 0.0}, std::pair{0.0, h}})
    for (const auto& [zlo, zhi] : {std::pair{-h, 0.0}, std::pair{0.0, h}})
      boxes.emplace_back(gp_Pnt(xlo, -h, zlo), gp_Pnt(xhi, h, zhi));
  return cylinderThroughBoxes(radius, h, boxes, "cylinder through a box grid");
}

Model makeTubeOnBlock(double side, double wall, double tubeHeight, double blockHeight) {
  if (!(wall > 0 && 2 * wall < side && tubeHeight > 0 && blockHeight > 0))
    throwInput("tube on block: needs 0 < 2 wall < side and positive heights");
  TopoDS_Compound compound;
  try {
    BRep_Builder builder;
    builder.MakeCompound(compound);
    TopoDS_Shape outer = BRepPrimAPI_MakeBox(gp_Pnt(0, 0, 0), gp_Pnt(side, side, tubeHeight)).Shape();
    TopoDS_Shape inner = BRepPrimAPI_MakeBox(gp_Pnt(wall, wall, -1), gp_Pnt(side - wall, side - wall, tubeHeight + 1)).Shape();
    BRepAlgoAPI_Cut tube(outer, inner);
    if (!tube.IsDone()) throwInput("tube on block: the boolean cut failed");
    builder.Add(compound, tube.Shape());
    builder.Add(compound, BRepPrimAPI_MakeBox(gp_Pnt(0, 0, -blockHeight), gp_Pnt(side, side, 0)).Shape());
  } catch (const Standard_Failure& failure) {
    rethrowOcc(failure, "tube on block", "making the shapes failed");
  }
  // Model construction runs the general fuse, which splits the block's top at the foot.
  return wrapShape(compound, "tube on block");
}

Model makeBoxWithEmbeddedFace() {
  TopoDS_Compound compound;
  try {
    BRep_Builder builder;
    builder.MakeCompound(compound);
    builder.Add(compound, BRepPrimAPI_MakeBox(gp_Pnt(0, 0, 0), gp_Pnt(1, 1, 1)).Shape());
    BRepBuilderAPI_MakePolygon square(gp_Pnt(0.5, 0.25, 0.25), gp_Pnt(0.5, 0.75, 0.25),
                                      gp_Pnt(0.5, 0.75, 0.75), gp_Pnt(0.5, 0.25, 0.75), true);
    builder.Add(compound, BRepBuilderAPI_MakeFace(square.Wire(), true).Face());
  } catch (const Standard_Failure& failure) {
    rethrowOcc(failure, "box with embedded face", "making the shapes failed");
  }
  // Model construction fuses the square into the box, where it becomes an INTERNAL face.
  return wrapShape(compound, "box with embedded face");
}

Model makeCylinder(double r, double h) {
  if (!(r > 0) || !(h > 0)) throwInput("cylinder: radius and height must be positive");
  try {
    return wrapShape(BRepPrimAPI_MakeCylinder(r, h).Shape(), "cylinder");
  } catch (const Standard_Failure& failure) {
    rethrowOcc(failure, "cylinder", "making the cylinder failed");
  }
}

namespace {

// A tube between cylinders of radii rInner < rOuter along +z from the origin, height h; the
// inner cylinder's seam (its x axis) turned by innerSeamDeg about z.
TopoDS_Shape ringShape(double rInner, double rOuter, double h, double innerSeamDeg, const char* what) {
  TopoDS_Shape ring;
  try {
    TopoDS_Shape outer = BRepPrimAPI_MakeCylinder(rOuter, h).Shape();
    const double a = innerSeamDeg * M_PI / 180.0;
    const gp_Ax2 axes(gp_Pnt(0, 0, 0), gp_Dir(0, 0, 1), gp_Dir(std::cos(a), std::sin(a), 0));
    TopoDS_Shape inner = BRepPrimAPI_MakeCylinder(axes, rInner, h).Shape();
    BRepAlgoAPI_Cut cut(outer, inner);
    if (!cut.IsDone()) throwInput(std::string(what) + ": the boolean cut failed");
    ring = cut.Shape();
  } catch (const Standard_Failure& failure) {
    rethrowOcc(failure, what, "making the ring failed");
  }
  return ring;
}

}  // namespace

Model makeRing(double rInner, double rOuter, double h, double innerSeamDeg) {
  if (!(rInner > 0) || !(rOuter > rInner) || !(h > 0))
    throwInput("ring: need 0 < inner radius < outer radius and a positive height");
  return wrapShape(ringShape(rInner, rOuter, h, innerSeamDeg, "ring"), "ring");
}

Model makePipeOnBlock(double rInner, double rOuter, double height, double blockHalfWidth,
                      double blockHeight) {
  if (!(rInner > 0) || !(rOuter > rInner) || !(height > 0) || !(blockHalfWidth > rOuter) ||
      !(blockHeight > 0))
    throwInput("pipe on block: need 0 < inner radius < outer radius < block half width and positive heights");
  TopoDS_Compound compound;
  try {
    BRep_Builder builder;
    builder.MakeCompound(compound);
    builder.Add(compound, ringShape(rInner, rOuter, height, 0.0, "pipe on block"));
    builder.Add(compound, BRepPrimAPI_MakeBox(gp_Pnt(-blockHalfWidth, -blockHalfWidth, -blockHeight),
                                              gp_Pnt(blockHalfWidth, blockHalfWidth, 0)).Shape());
  } catch (const Standard_Failure& failure) {
    rethrowOcc(failure, "pipe on block", "making the shapes failed");
  }
  // Model construction runs the general fuse, which splits the block's top at the foot.
  return wrapShape(compound, "pipe on block");
}

Model makeSplitWallSlab(const Vec3& lo, const Vec3& hi, const std::vector<double>& topCuts,
                        const std::vector<double>& bottomCuts,
                        const std::vector<std::pair<double, double>>& sideCuts) {
  TopoDS_Shape slab;
  try {
    TopoDS_Shape box = BRepPrimAPI_MakeBox(occ::toPnt(lo), occ::toPnt(hi)).Shape();
    // Lines x = c across the top or bottom face, imprinted by the general fuse splitter.
    TopTools_ListOfShape arguments, tools;
    arguments.Append(box);
    auto cut = [&](double x, double z) {
      if (!(x > lo.x() && x < hi.x())) throwInput("split slab: cuts must lie inside the slab");
      tools.Append(BRepBuilderAPI_MakeEdge(gp_Pnt(x, lo.y(), z), gp_Pnt(x, hi.y(), z)).Edge());
    };
    for (double x : topCuts) cut(x, hi.z());
    for (double x : bottomCuts) cut(x, lo.z());
    for (auto [xb, xt] : sideCuts) {
      if (!(xb > lo.x() && xb < hi.x() && xt > lo.x() && xt < hi.x()))
        throwInput("split slab: side cuts must lie inside the slab");
      tools.Append(BRepBuilderAPI_MakeEdge(gp_Pnt(xb, lo.y(), lo.z()), gp_Pnt(xt, lo.y(), hi.z())).Edge());
    }
    BRepAlgoAPI_Splitter splitter;
    splitter.SetArguments(arguments);
    splitter.SetTools(tools);
    splitter.Build();
    if (!splitter.IsDone()) throwInput("split slab: the splitter failed");
    slab = splitter.Shape();
  } catch (const Standard_Failure& failure) {
    rethrowOcc(failure, "split slab", "making the slab failed");
  }
  return wrapShape(slab, "split slab");
}

namespace {

// The outer box [-h, h]^3 minus `inner`, as one solid (the fluid).
Model cutFromBox(const TopoDS_Shape& inner, double halfWidth, const std::string& name) {
  TopoDS_Shape fluid;
  try {
    TopoDS_Shape box = BRepPrimAPI_MakeBox(gp_Pnt(-halfWidth, -halfWidth, -halfWidth),
                                           gp_Pnt(halfWidth, halfWidth, halfWidth)).Shape();
    BRepAlgoAPI_Cut cut(box, inner);
    if (!cut.IsDone()) throwInput(name + ": the boolean cut failed");
    fluid = cut.Shape();
  } catch (const Standard_Failure& failure) {
    rethrowOcc(failure, name, "making the shape failed");
  }
  return wrapShape(fluid, name);
}

}  // namespace

Model makeSphereInBox(double radius, double halfWidth) {
  if (!(radius > 0) || !(halfWidth > radius))
    throwInput("sphere in box: need 0 < radius < half-width");
  TopoDS_Shape sphere;
  try {
    sphere = BRepPrimAPI_MakeSphere(radius).Shape();
  } catch (const Standard_Failure& failure) {
    rethrowOcc(failure, "sphere in box", "making the sphere failed");
  }
  return cutFromBox(sphere, halfWidth, "sphere in box");
}

Model makeCubeInBox(double innerHalfWidth, double halfWidth) {
  if (!(innerHalfWidth > 0) || !(halfWidth > innerHalfWidth))
    throwInput("cube in box: need 0 < inner half-width < half-width");
  TopoDS_Shape cube;
  try {
    const double a = innerHalfWidth;
    cube = BRepPrimAPI_MakeBox(gp_Pnt(-a, -a, -a), gp_Pnt(a, a, a)).Shape();
  } catch (const Standard_Failure& failure) {
    rethrowOcc(failure, "cube in box", "making the cube failed");
  }
  return cutFromBox(cube, halfWidth, "cube in box");
}

Model makeWingStubOnWall(double chord, double span, double halfWidth) {
  if (!(chord > 0) || !(span > 0) || !(chord < 1.6 * halfWidth) || !(span < 1.6 * halfWidth))
    throwInput("wing stub on wall: the wing must fit inside the box");
  TopoDS_Shape wing;
  try {
    const double h = halfWidth;
    // NACA 0012 half-thickness (closed at the trailing edge): the upper and the lower
    // surface as two B-splines from the sharp trailing edge to the leading edge, in the
    // plane y = y0 below the wall.
    constexpr int kPoints = 25;
    const double x0 = -0.5 * chord, y0 = -h - 0.1 * span;
    auto thickness = [&](double t) {
      return 0.6 * chord * (0.2969 * std::sqrt(t) - 0.1260 * t - 0.3516 * t * t + 0.2843 * t * t * t -
                            0.1036 * t * t * t * t);
    };
    BRepBuilderAPI_MakeWire wire;
    for (double side : {1.0, -1.0}) {
      TColgp_Array1OfPnt pts(1, kPoints);
      for (int i = 0; i < kPoints; ++i) {
        // Cosine spacing from t = 1 (TE) to 0 (LE), finer at both ends.
        const double t = 0.5 * (1 + std::cos(M_PI * double(i) / (kPoints - 1)));
        const double z = i == 0 || i == kPoints - 1 ? 0.0 : side * thickness(t);
        pts.SetValue(i + 1, gp_Pnt(x0 + chord * t, y0, z));
      }
      GeomAPI_PointsToBSpline fit(pts, 3, 8, GeomAbs_C2, 1e-6 * chord);
      wire.Add(BRepBuilderAPI_MakeEdge(fit.Curve()).Edge());
    }
    const TopoDS_Face profile = BRepBuilderAPI_MakeFace(wire.Wire(), /*onlyPlane=*/true).Face();
    wing = BRepPrimAPI_MakePrism(profile, gp_Vec(0, 1.1 * span, 0)).Shape();
  } catch (const Standard_Failure& failure) {
    rethrowOcc(failure, "wing stub on wall", "making the wing failed");
  }
  return cutFromBox(wing, halfWidth, "wing stub on wall");
}

Model makeCreasedBox(double creaseDeg, double halfWidth) {
  if (!(std::abs(creaseDeg) < 40))
    throwInput("creased box: the crease must turn the floor by less than 40 degrees");
  TopoDS_Shape box;
  try {
    // The section in the plane y = -h, extruded along +y.
    const double h = halfWidth, rise = h * std::tan(creaseDeg * M_PI / 180.0);
    BRepBuilderAPI_MakePolygon section;
    for (const gp_Pnt& p : {gp_Pnt(-h, -h, -h), gp_Pnt(0, -h, -h), gp_Pnt(h, -h, -h + rise),
                            gp_Pnt(h, -h, h), gp_Pnt(-h, -h, h)})
      section.Add(p);
    section.Close();
    const TopoDS_Face face = BRepBuilderAPI_MakeFace(section.Wire(), /*onlyPlane=*/true).Face();
    box = BRepPrimAPI_MakePrism(face, gp_Vec(0, 2 * h, 0)).Shape();
  } catch (const Standard_Failure& failure) {
    rethrowOcc(failure, "creased box", "making the box failed");
  }
  return wrapShape(box, "creased box");
}

Model makeFlangedWeb(double flangeWidth, double flangeThickness, double webThickness,
                     double webHeight, double length) {
  if (!(webThickness > 0) || !(webThickness < flangeWidth) || !(flangeThickness > 0) ||
      !(webHeight > 0) || !(length > 0))
    throwInput("flanged web: the web must be positive and narrower than the flanges");
  TopoDS_Shape solid;
  try {
    const double b = 0.5 * flangeWidth, w = 0.5 * webThickness, t = flangeThickness;
    const double top = 2 * t + webHeight;
    BRepBuilderAPI_MakePolygon section;  // the I in the plane y = 0, counter-clockwise
    for (const gp_Pnt& p : {gp_Pnt(-b, 0, 0), gp_Pnt(b, 0, 0), gp_Pnt(b, 0, t), gp_Pnt(w, 0, t),
                            gp_Pnt(w, 0, top - t), gp_Pnt(b, 0, top - t), gp_Pnt(b, 0, top),
                            gp_Pnt(-b, 0, top), gp_Pnt(-b, 0, top - t), gp_Pnt(-w, 0, top - t),
                            gp_Pnt(-w, 0, t), gp_Pnt(-b, 0, t)})
      section.Add(p);
    section.Close();
    const TopoDS_Face face = BRepBuilderAPI_MakeFace(section.Wire(), /*onlyPlane=*/true).Face();
    solid = BRepPrimAPI_MakePrism(face, gp_Vec(0, length, 0)).Shape();
  } catch (const Standard_Failure& failure) {
    rethrowOcc(failure, "flanged web", "making the solid failed");
  }
  return wrapShape(solid, "flanged web");
}

Model makeFilletedLBracket(double baseWidth, double baseHeight, double legThickness,
                           double legHeight, double filletRadius, double length) {
  const double w = baseWidth, hb = baseHeight, t = legThickness, top = baseHeight + legHeight,
               r = filletRadius;
  if (!(t > 0) || !(r > 0) || !(t + r < w) || !(r < legHeight) || !(hb > 0) || !(length > 0))
    throwInput("L-bracket: the leg and its fillet must fit on the base");
  TopoDS_Shape solid;
  try {
    auto at = [](double x, double z) { return gp_Pnt(x, 0, z); };
    BRepBuilderAPI_MakeWire wire;
    auto line = [&](const gp_Pnt& a, const gp_Pnt& b) { wire.Add(BRepBuilderAPI_MakeEdge(a, b).Edge()); };
    line(at(0, 0), at(w, 0));
    line(at(w, 0), at(w, hb));
    line(at(w, hb), at(t + r, hb));
    // The fillet: a quarter circle about (t + r, hb + r) from the base's top to the leg.
    const double s = std::sqrt(0.5);
    wire.Add(BRepBuilderAPI_MakeEdge(
                 GC_MakeArcOfCircle(at(t + r, hb), at(t + r - s * r, hb + r - s * r), at(t, hb + r)).Value())
                 .Edge());
    line(at(t, hb + r), at(t, top));
    line(at(t, top), at(0, top));
    line(at(0, top), at(0, 0));
    const TopoDS_Face face = BRepBuilderAPI_MakeFace(wire.Wire(), /*onlyPlane=*/true).Face();
    solid = BRepPrimAPI_MakePrism(face, gp_Vec(0, length, 0)).Shape();
  } catch (const Standard_Failure& failure) {
    rethrowOcc(failure, "L-bracket", "making the solid failed");
  }
  return wrapShape(solid, "L-bracket");
}

Model makeBossedBox(double length, double width, double height, double wall, double bossRadius) {
  const double t = wall, r = bossRadius;
  if (!(t > 0) || !(r > t) || !(2 * (t + r) < std::min(length, width)) || !(height > 2 * t))
    throwInput("bossed box: the walls and the bosses must fit in the box");
  TopoDS_Shape solid;
  try {
    const TopoDS_Shape outer = BRepPrimAPI_MakeBox(gp_Pnt(0, 0, 0), gp_Pnt(length, width, height)).Shape();
    // The cavity runs out through the top, so the cut leaves no face at z = height inside.
    const TopoDS_Shape inner =
        BRepPrimAPI_MakeBox(gp_Pnt(t, t, t), gp_Pnt(length - t, width - t, 2 * height)).Shape();
    TopoDS_Shape box = BRepAlgoAPI_Cut(outer, inner).Shape();
    for (double x : {t, length - t})
      for (double y : {t, width - t}) {
        const TopoDS_Shape boss =
            BRepPrimAPI_MakeCylinder(gp_Ax2(gp_Pnt(x, y, 0), gp_Dir(0, 0, 1)), r, height).Shape();
        // The quarter of the boss inside the cavity (the rest lies in the walls).
        const TopoDS_Shape clipped = BRepAlgoAPI_Common(boss, outer).Shape();
        box = BRepAlgoAPI_Fuse(box, clipped).Shape();
      }
    ShapeUpgrade_UnifySameDomain unify(box, true, true, false);
    unify.Build();
    solid = unify.Shape();
  } catch (const Standard_Failure& failure) {
    rethrowOcc(failure, "bossed box", "making the solid failed");
  }
  return wrapShape(solid, "bossed box");
}

Model makeRibbedBlock(double length, double width, double height, double rib, double ribHeight) {
  if (!(rib > 0) || !(rib < width) || !(height > 0) || !(ribHeight > 0) || !(length > 0))
    throwInput("ribbed block: the rib must be thinner than the block is wide, all sizes positive");
  TopoDS_Shape solid;
  try {
    const TopoDS_Shape block = BRepPrimAPI_MakeBox(gp_Pnt(0, 0, 0), gp_Pnt(length, width, height)).Shape();
    const double y0 = 0.5 * (width - rib);
    const TopoDS_Shape fin =
        BRepPrimAPI_MakeBox(gp_Pnt(0, y0, height), gp_Pnt(length, y0 + rib, height + ribHeight)).Shape();
    // Unified, so that each end is one planar face with the rib's end section in it.
    ShapeUpgrade_UnifySameDomain unify(BRepAlgoAPI_Fuse(block, fin).Shape(), true, true, false);
    unify.Build();
    solid = unify.Shape();
  } catch (const Standard_Failure& failure) {
    rethrowOcc(failure, "ribbed block", "making the solid failed");
  }
  return wrapShape(solid, "ribbed block");
}

Model makeBoxOnFloor(double innerHalfWidth, double innerHeight, double halfWidth) {
  if (!(innerHalfWidth > 0) || !(halfWidth > innerHalfWidth) || !(innerHeight > 0) ||
      !(innerHeight < 2 * halfWidth))
    throwInput("box on floor: need 0 < inner half-width < half-width, 0 < height < 2 half-width");
  TopoDS_Shape cube;
  try {
    const double a = innerHalfWidth, h = halfWidth;
    // From below the floor (so the cut leaves no sliver) up to the box's top.
    cube = BRepPrimAPI_MakeBox(gp_Pnt(-a, -a, -2 * h), gp_Pnt(a, a, -h + innerHeight)).Shape();
  } catch (const Standard_Failure& failure) {
    rethrowOcc(failure, "box on floor", "making the box failed");
  }
  return cutFromBox(cube, halfWidth, "box on floor");
}

Model makeCylinderThroughBox(double radius, double tiltDeg, double halfWidth) {
  const double tilt = tiltDeg * M_PI / 180.0;
  if (!(radius > 0) || !(tiltDeg >= 0) || !(tiltDeg < 60) ||
      !(halfWidth * std::tan(tilt) + radius / std::cos(tilt) < 0.9 * halfWidth))
    throwInput("cylinder through box: the cylinder must leave through the floor and the top");
  TopoDS_Shape cylinder;
  try {
    // Axis through the centre, tilted about y; long enough to pierce floor and top.
    const gp_Dir axis(std::sin(tilt), 0, std::cos(tilt));
    const double length = 4 * halfWidth / std::cos(tilt);
    const gp_Pnt start(-0.5 * length * axis.X(), 0, -0.5 * length * axis.Z());
    cylinder = BRepPrimAPI_MakeCylinder(gp_Ax2(start, axis), radius, length).Shape();
  } catch (const Standard_Failure& failure) {
    rethrowOcc(failure, "cylinder through box", "making the cylinder failed");
  }
  return cutFromBox(cylinder, halfWidth, "cylinder through box");
}

Model makeNotchedCubeInBox(double innerHalfWidth, double notch, double halfWidth) {
  if (!(innerHalfWidth > 0) || !(halfWidth > innerHalfWidth) || !(notch > 0) ||
      !(notch < 2 * innerHalfWidth))
    throwInput("notched cube in box: need 0 < notch < 2 inner half-width < 2 half-width");
  TopoDS_Shape body;
  try {
    const double a = innerHalfWidth;
    // The notch runs along y through the whole cube, cut from the +x +z edge: two faces
    // meeting at a concave edge seen from the fluid.
    const TopoDS_Shape cube = BRepPrimAPI_MakeBox(gp_Pnt(-a, -a, -a), gp_Pnt(a, a, a)).Shape();
    const TopoDS_Shape cut =
        BRepPrimAPI_MakeBox(gp_Pnt(a - notch, -2 * a, a - notch), gp_Pnt(2 * a, 2 * a, 2 * a))
            .Shape();
    BRepAlgoAPI_Cut op(cube, cut);
    if (!op.IsDone()) throwInput("notched cube in box: cutting the notch failed");
    body = op.Shape();
  } catch (const Standard_Failure& failure) {
    rethrowOcc(failure, "notched cube in box", "making the notched cube failed");
  }
  return cutFromBox(body, halfWidth, "notched cube in box");
}

Model makeRecessedCubeInBox(double innerHalfWidth, double width, double length, double depth,
                            double halfWidth) {
  const double a = innerHalfWidth;
  if (!(a > 0) || !(halfWidth > a) || !(width > 0) || !(width < 2 * a) || !(length > 0) ||
      !(depth > 0) || !(depth < 2 * a))
    throwInput("recessed cube in box: need 0 < width, depth < 2 inner half-width < 2 "
               "half-width and 0 < length");
  TopoDS_Shape body;
  try {
    // The recess is cut from above (z = a) to depth `depth`; a length past the cube makes
    // it a slot through the cube along y, a shorter one a closed pocket.
    const double l = std::min(length / 2, 2 * a);
    const TopoDS_Shape cube = BRepPrimAPI_MakeBox(gp_Pnt(-a, -a, -a), gp_Pnt(a, a, a)).Shape();
    const TopoDS_Shape recess =
        BRepPrimAPI_MakeBox(gp_Pnt(-width / 2, -l, a - depth), gp_Pnt(width / 2, l, 2 * a))
            .Shape();
    BRepAlgoAPI_Cut op(cube, recess);
    if (!op.IsDone()) throwInput("recessed cube in box: cutting the recess failed");
    body = op.Shape();
  } catch (const Standard_Failure& failure) {
    rethrowOcc(failure, "recessed cube in box", "making the recessed cube failed");
  }
  return cutFromBox(body, halfWidth, "recessed cube in box");
}

Model makeSphereNearWall(double radius, double gap, double halfWidth) {
  if (!(radius > 0) || !(gap > 0) || !(halfWidth > radius + gap / 2))
    throwInput("sphere near wall: need 0 < radius, 0 < gap and radius + gap / 2 < half-width");
  TopoDS_Shape sphere;
  try {
    sphere = BRepPrimAPI_MakeSphere(gp_Pnt(0, 0, -halfWidth + gap + radius), radius).Shape();
  } catch (const Standard_Failure& failure) {
    rethrowOcc(failure, "sphere near wall", "making the sphere failed");
  }
  return cutFromBox(sphere, halfWidth, "sphere near wall");
}

Model makeTwoBoxesInBox(double gap, double halfWidth) {
  if (!(gap > 0) || !(halfWidth > 1 + gap / 2))
    throwInput("two boxes in box: need 0 < gap and 1 + gap / 2 < half-width");
  TopoDS_Shape boxes;
  try {
    const double g = gap / 2;
    const TopoDS_Shape left =
        BRepPrimAPI_MakeBox(gp_Pnt(-1 - g, -0.5, -0.5), gp_Pnt(-g, 0.5, 0.5)).Shape();
    const TopoDS_Shape right =
        BRepPrimAPI_MakeBox(gp_Pnt(g, -0.5, -0.5), gp_Pnt(1 + g, 0.5, 0.5)).Shape();
    BRep_Builder builder;
    TopoDS_Compound both;
    builder.MakeCompound(both);
    builder.Add(both, left);
    builder.Add(both, right);
    boxes = both;
  } catch (const Standard_Failure& failure) {
    rethrowOcc(failure, "two boxes in box", "making the boxes failed");
  }
  return cutFromBox(boxes, halfWidth, "two boxes in box");
}

void writeBrep(const Model& model, const std::string& path) {
  const TopoDS_Shape& shape = ModelImpl::of(model).shape;
  writeAtomically(path, "BREP", [&](const std::string& tmp) {
    return bool(BRepTools::Write(shape, tmp.c_str()));
  });
}

void writeStep(const Model& model, const std::string& path) {
  const ModelImpl& m = ModelImpl::of(model);
  writeAtomically(path, "STEP", [&](const std::string& tmp) {
    XCAFDoc_ShapeTool::SetAutoNaming(false);
    Handle(XCAFApp_Application) app = XCAFApp_Application::GetApplication();
    Handle(TDocStd_Document) doc;
    app->NewDocument("MDTV-XCAF", doc);
    Handle(XCAFDoc_ShapeTool) shapeTool = XCAFDoc_DocumentTool::ShapeTool(doc->Main());
    // An assembly with one part per top-level shape: each solid's name becomes its product
    // name, and named faces become named sub-shapes of their part.
    // makePrepare = false: preparing would copy the solids, and the copies have no names.
    const TDF_Label root = shapeTool->AddShape(m.shape, true, false);
    TDF_LabelSequence parts;
    if (XCAFDoc_ShapeTool::IsAssembly(root))
      XCAFDoc_ShapeTool::GetComponents(root, parts);
    else
      parts.Append(root);
    for (int i = 1; i <= parts.Length(); ++i) {
      TDF_Label part = parts.Value(i);
      TopLoc_Location loc;
      if (XCAFDoc_ShapeTool::IsReference(part)) {
        loc = XCAFDoc_ShapeTool::GetLocation(part);
        XCAFDoc_ShapeTool::GetReferredShape(parts.Value(i), part);
      }
      const TopoDS_Shape partShape = XCAFDoc_ShapeTool::GetShape(part);
      const TopoDS_Shape placed = partShape.Moved(loc);
      if (placed.ShapeType() == TopAbs_SOLID) {
        const int r = m.tagOf(3, placed);
        if (r >= 0 && !m.names[3][r].empty())
          TDataStd_Name::Set(part, TCollection_ExtendedString(m.names[3][r].c_str(), true));
      }
      for (TopExp_Explorer ex(partShape, TopAbs_FACE); ex.More(); ex.Next()) {
        const int f = m.tagOf(2, ex.Current().Moved(loc));
        if (f < 0 || m.names[2][f].empty()) continue;
        const TDF_Label sub = shapeTool->AddSubShape(part, ex.Current());
        if (!sub.IsNull())
          TDataStd_Name::Set(sub, TCollection_ExtendedString(m.names[2][f].c_str(), true));
      }
    }
    STEPCAFControl_Writer writer;
    // The parameter exists once the writer's constructor has initialised the controller.
    Interface_Static::SetIVal("write.stepcaf.subshapes.name", 1);
    writer.SetNameMode(true);
    bool ok = writer.Transfer(doc, STEPControl_AsIs) &&
              writer.Write(tmp.c_str()) == IFSelect_RetDone;
    app->Close(doc);
    return ok;
  });
}

}  // namespace galm::model
