#pragma once
/// \file Model.h
/// The geometric model (thesis 3.2.1): a non-manifold boundary representation read from
/// STEP, IGES or BREP, with model entities numbered 0-based per dimension, face uses and
/// their regions, radial order of face uses around edges, and the narrow geometry queries
/// the meshing algorithms need. OCCT lives behind this interface; no OCCT type leaves the
/// model folder (the native shape is handed to Gmsh only as an opaque pointer).

#include <array>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "common/EntityId.h"
#include "common/Vec.h"

namespace galm::model {

/// How a model face is used by the regions (Defs. 3.3, 3.4).
enum class FaceType {
  Boundary,   ///< one use bounds a region, the other bounds nothing (2-manifold face)
  Interface,  ///< the two uses bound two different regions
  Embedded,   ///< both uses bound the same region
  Free,       ///< neither use bounds a region (a sheet outside every solid)
};

/// Name of a face type ("boundary", "interface", "embedded", "free").
const char* nameOf(FaceType type);

/// Axis-aligned box.
struct Box {
  Vec3 lo = Vec3::Constant(1e300);   ///< minimum corner
  Vec3 hi = Vec3::Constant(-1e300);  ///< maximum corner
  /// Grows the box to contain p.
  void add(const Vec3& p) { lo = lo.cwiseMin(p); hi = hi.cwiseMax(p); }
  /// Length of the diagonal (0 for an empty box).
  double diagonal() const { return lo.x() > hi.x() ? 0.0 : (hi - lo).norm(); }
};

/// Parameter range of a face (u, v) or an edge (u only), with periodicity.
struct ParamRange {
  Vec2 lo = Vec2::Zero();                           ///< lower bounds (u, v)
  Vec2 hi = Vec2::Zero();                           ///< upper bounds (u, v)
  std::array<bool, 2> periodic = {false, false};    ///< periodic in u / v
  Vec2 period = Vec2::Zero();                       ///< period in u / v where periodic
};

/// Result of a closest-point query.
struct ClosestPoint {
  Vec3 point = Vec3::Zero();     ///< the closest point on the entity
  Vec2 param = Vec2::Zero();     ///< its parameters (u, v) on a face, (t, 0) on an edge
  double distance = 0.0;         ///< distance from the query point
};

/// Principal curvatures at a point of a face (signs follow the face's +1 normal).
struct Curvature {
  double kmin = 0.0;                 ///< minimum principal curvature
  double kmax = 0.0;                 ///< maximum principal curvature
  Vec3 dirMin = Vec3::Zero();        ///< direction of kmin (zero where undefined, e.g. umbilic)
  Vec3 dirMax = Vec3::Zero();        ///< direction of kmax
};

/// Options of model construction from a file.
struct LoadOptions {
  bool sew = true;                 ///< sew free faces into shells (IGES often has free faces)
  double sewTolerance = 0.0;       ///< sewing tolerance; 0: 1e-6 of the bounding-box diagonal
  bool makeConformal = true;       ///< general fuse of several solids so shared faces merge
  bool heal = true;                ///< ShapeFix the input before anything else
  /// Read (and heal, sew, fuse) in a child process, so that a crash of OCCT's readers on a
  /// corrupt file is an input error, not a crash of galm; false only to debug the reader.
  bool readInChild = true;
};

/// One entry of the radial order of face uses around a model edge.
struct RadialUse {
  FaceUse use;       ///< the face use
  double angle = 0;  ///< angle (radians, [0, 2pi)) of the face's half-plane around the edge
};

class ModelImpl;

/// The geometric model. Cheap to move; not copyable.
class Model {
 public:
  /// Reads STEP (.step/.stp), IGES (.iges/.igs) or BREP (.brep) by extension, heals, sews
  /// free faces, builds solids where shells close and makes several solids conformal.
  /// Throws Error(Input) naming the file and the cause on any failure.
  static Model load(const std::string& path, const LoadOptions& options = {});

  /// Wraps an OCCT TopoDS_Shape given as an opaque pointer (for the model folder's own
  /// constructors and tests). The shape is copied (OCCT handles are shared, not deep-copied).
  static Model fromNativeShape(const void* topoDsShape, const LoadOptions& options = {},
                               const std::string& sourceName = "shape");

  Model(Model&&) noexcept;
  Model& operator=(Model&&) noexcept;
  ~Model();

  // ---- identification -------------------------------------------------------------
  /// The file (or name) the model came from.
  const std::string& sourceName() const;
  /// What loading could not keep, one line each (a STEP or IGES file read without its
  /// names, say), for the caller to print as warnings.
  const std::vector<std::string>& warnings() const;
  /// Number of entities of dimension dim (0..3).
  int count(int dim) const;
  /// Name from the CAD file (STEP/IGES product or entity names); empty where there is none.
  const std::string& name(EntityId e) const;
  /// The shape as an opaque `const TopoDS_Shape*`, for Gmsh's importShapesNativePointer.
  const void* nativeShape() const;
  /// Sets the name of entity e (for models built in code; writeStep writes region and face
  /// names). Not to be called while other threads query the model.
  void setName(EntityId e, const std::string& name);

  // ---- topology -------------------------------------------------------------------
  /// One-level downward adjacency: region -> faces, face -> edges, edge -> vertices
  /// (edge: start then end vertex; a closed edge lists its vertex once). Sorted by tag
  /// except for edges.
  const std::vector<int>& boundary(EntityId e) const;
  /// One-level upward adjacency: vertex -> edges, edge -> faces, face -> regions; sorted.
  const std::vector<int>& upward(EntityId e) const;
  /// The region bounded by a face use, if any.
  std::optional<int> regionOf(FaceUse use) const;
  /// Face type (Defs. 3.3, 3.4).
  FaceType faceType(int face) const;
  /// Edges of `face` used by no other face: the free edges of an embedded or free face.
  std::vector<int> freeEdges(int face) const;
  /// The face uses around `edge` in radial (right-handed about the edge tangent) order: two
  /// entries per face, the -1 and +1 uses, ordered so that consecutive uses (ending with
  /// the wrap-around pair) bound the same wedge of space; the angle of the first face is 0.
  /// Precisely: entries 2i and 2i+1 are the two uses of one half-plane, entries 2i+1 and
  /// 2i+2 (and the last and the first) bound one wedge. A seam gives its face twice; a
  /// degenerated edge (a pole) gives an empty list.
  std::vector<RadialUse> radialUses(int edge) const;
  /// Face uses bounding region r.
  std::vector<FaceUse> usesOfRegion(int region) const;

  // ---- geometry -------------------------------------------------------------------
  /// Location of a model vertex.
  Vec3 vertexPoint(int vertex) const;
  /// Point on an edge at parameter t.
  Vec3 edgePoint(int edge, double t) const;
  /// Unit tangent of an edge at t, along increasing t.
  Vec3 edgeTangent(int edge, double t) const;
  /// Point on a face at (u, v).
  Vec3 facePoint(int face, const Vec2& uv) const;
  /// Unit normal of face use `use` at (u, v): `use.side` times the face's normal, where the
  /// face's (+1) normal is the surface normal with OCCT's face orientation applied.
  Vec3 normal(FaceUse use, const Vec2& uv) const;
  /// Closest point on a face (respecting its trimming), optionally from a parameter guess.
  ClosestPoint closestPointOnFace(int face, const Vec3& p,
                                  const std::optional<Vec2>& guess = std::nullopt) const;
  /// Closest point on an edge.
  ClosestPoint closestPointOnEdge(int edge, const Vec3& p) const;
  /// True if (u, v) lies inside the trimmed face (on the boundary counts as inside).
  bool faceContains(int face, const Vec2& uv) const;
  /// Parameter range and periodicity of a face (dim 2) or an edge (dim 1, v unused).
  ParamRange paramRange(EntityId e) const;
  /// Principal curvatures of a face at (u, v).
  Curvature curvature(int face, const Vec2& uv) const;
  /// Geometric tolerance of a vertex, edge or face, as stored on the shape (not raised to
  /// OCCT's absolute 1e-7 as BRep_Tool::Tolerance reads it, so that it scales with the model).
  double tolerance(EntityId e) const;
  /// Bounding box of an entity; of the whole model for EntityId{} (none).
  Box boundingBox(EntityId e = {}) const;
  /// Length of an edge, area of a face, volume of a region (exact CAD measures).
  double measure(EntityId e) const;
  /// Centre of mass of an edge, face or region (uniform density); a vertex's point.
  Vec3 centroid(EntityId e) const;
  /// True if p lies strictly inside region r.
  bool regionContains(int region, const Vec3& p) const;

 private:
  explicit Model(std::unique_ptr<ModelImpl> impl);
  std::unique_ptr<ModelImpl> impl_;
  friend class ModelImpl;
};

}  // namespace galm::model
