#pragma once
/// \file ModelImpl.h
/// Private implementation of model::Model: the final OCCT shape, its entity maps (numbered
/// once, 0-based), names, adjacency and face-use tables, and per-entity geometry handles.
/// Included only by the model folder's .cpp files.

#include <array>
#include <string>
#include <vector>

#include <Geom2d_Curve.hxx>
#include <Geom_Curve.hxx>
#include <Geom_Surface.hxx>
#include <Standard_Failure.hxx>
#include <BRepTopAdaptor_FClass2d.hxx>
#include <TopTools_IndexedMapOfShape.hxx>
#include <TopoDS_Shape.hxx>

#include <memory>
#include <mutex>

#include "common/Check.h"
#include "common/Error.h"
#include "model/Model.h"

namespace galm::model {

/// A shape and the name the CAD file gave it; names follow shapes through healing, sewing
/// and the general fuse by their histories.
struct NamedShape {
  TopoDS_Shape shape;  ///< the named sub-shape (vertex, edge, face, shell or solid)
  std::string name;    ///< its name
};
/// All names of a shape under construction.
using NameList = std::vector<NamedShape>;

/// What the readers give back: the shape and its names.
struct ReadResult {
  TopoDS_Shape shape;  ///< everything the file holds, as one shape (usually a compound)
  NameList names;      ///< names of solids, faces, ... from the file
  std::vector<std::string> warnings;  ///< what the reader could not keep (names without XCAF)
};

/// Reads a STEP, IGES or BREP file by extension; throws Error(Input) "<path>: <cause>".
ReadResult readShapeFile(const std::string& path);

/// The shape after heal, sew, make solids, general fuse and embedding of loose faces that
/// lie inside a solid (added to it as INTERNAL faces), with its names.
struct ConformResult {
  TopoDS_Shape shape;  ///< final shape
  NameList names;      ///< names on the final shape
  std::vector<std::string> warnings;  ///< the reader's warnings, for Model::warnings
};

/// Heals, sews, builds solids and makes the solids conformal (Conform.cpp).
ConformResult conformShape(const TopoDS_Shape& shape, NameList names,
                           const LoadOptions& options, const std::string& source);

/// Reads and conforms a file in this process (readShapeFile, then conformShape).
ConformResult readAndConform(const std::string& path, const LoadOptions& options);

/// readAndConform in a forked child process first (IsolatedRead.cpp): a crash of OCCT's
/// readers on a corrupt file becomes an Error(Input) naming the file and the signal; after
/// the child's success, readAndConform here. fork = false skips the child (to debug the
/// reader).
ConformResult readAndConformInChild(const std::string& path, const LoadOptions& options, bool fork = true);

/// Rethrows a caught OCCT failure as Error(Input) with "<source>: <what>: <OCCT message>".
[[noreturn]] void rethrowOcc(const Standard_Failure& failure, const std::string& source,
                             const std::string& what);

/// Per-face geometry prepared once: evaluation of Geom_Surface is thread-safe, an adaptor's
/// cache is not, so queries evaluate the located surface directly.
struct FaceGeom {
  Handle(Geom_Surface) surface;  ///< located surface
  /// Point-in-face classifier in (u, v), built once on first use (see faceContains()).
  mutable std::shared_ptr<BRepTopAdaptor_FClass2d> classifier;
  std::shared_ptr<std::once_flag> classifierOnce = std::make_shared<std::once_flag>();
  double sign = 1.0;             ///< -1 if the stored face is TopAbs_REVERSED
  double umin = 0, umax = 0, vmin = 0, vmax = 0;  ///< UV bounds of the trimmed face
  double tolerance = 1e-7;       ///< storedTolerance of the face
};

/// The tolerance stored on a vertex, edge or face, as it is: BRep_Tool::Tolerance raises
/// what it reads to Precision::Confusion() (an absolute 1e-7), so that a part scaled down
/// would keep tolerances that did not scale. 0 for other shapes.
double storedTolerance(const TopoDS_Shape& s);

/// Per-edge geometry prepared once.
struct EdgeGeom {
  Handle(Geom_Curve) curve;  ///< located 3D curve (null for degenerated edges)
  double first = 0, last = 0;  ///< parameter range
  bool degenerated = false;    ///< BRep_Tool::Degenerated
};

/// The model's data; everything is computed in build() and read-only afterwards, so const
/// queries may run concurrently.
class ModelImpl {
 public:
  /// Builds a model from a final shape (conformShape's result).
  static Model build(ConformResult conformed, const std::string& source);

  /// Wraps an impl into a Model (Model's constructor is private).
  static Model wrap(std::unique_ptr<ModelImpl> impl) { return Model(std::move(impl)); }
  /// Access to a model's impl.
  static const ModelImpl& of(const Model& m) { return *m.impl_; }

  /// The OCCT shape of entity e (throws Internal for a bad id).
  const TopoDS_Shape& shapeOf(EntityId e) const;
  /// Checks that e is a valid entity of dimension dim (any if -1).
  void check(EntityId e, int dim = -1) const;
  /// Tag of a shape of dimension dim in the maps, or -1.
  int tagOf(int dim, const TopoDS_Shape& s) const;
  /// Unit (+1) normal of a face at (u, v); steps toward the face's middle at a singular point.
  Vec3 faceNormal(int face, double u, double v) const;
  /// (u, v) shifted by whole periods into the face's UV bounds where the surface is periodic.
  Vec2 wrapUV(int face, const Vec2& uv) const;

  std::string source;                               ///< file or name
  std::vector<std::string> warnings;                ///< what loading could not keep
  TopoDS_Shape shape;                               ///< final shape (nativeShape)
  std::array<TopTools_IndexedMapOfShape, 4> maps;   ///< per dimension, 1-based in OCCT
  std::array<std::vector<std::string>, 4> names;    ///< per dimension, per tag
  std::array<std::vector<std::vector<int>>, 4> down;  ///< boundary(e)
  std::array<std::vector<std::vector<int>>, 4> up;    ///< upward(e)
  /// region bounded by each face use: [face][0] side -1, [face][1] side +1; -1 for none
  std::vector<std::array<int, 2>> faceRegion;
  std::vector<FaceGeom> faces;                      ///< per face tag
  std::vector<EdgeGeom> edges;                      ///< per edge tag
  Box box;                                          ///< bounding box of the whole model
  std::vector<char> regionInverted;                 ///< solid found inside out (uses flipped)

 private:
  void number();
  void buildAdjacency();
  void buildUses();
  void buildGeometry();
  void assignNames(const NameList& list);
};

/// Index for the faceRegion array of a use side.
inline int sideIndex(int side) { return side > 0 ? 1 : 0; }

}  // namespace galm::model
