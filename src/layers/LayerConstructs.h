#pragma once
/// \file LayerConstructs.h
/// The boundary layer constructs of thesis 5.2 and 7.9 as *curve triangles* (LayerCells.h):
/// the prism stack of every layered mesh face use, and the blends that fill the gaps where
/// neighbouring face uses grow from different growth curves of one vertex.
///
///  - Edge blends (7.9, Fig. 7.12-7.13): across a mesh edge whose two face uses use
///    different curves at either end, the strip between the two prism stacks. At each end
///    the strip runs along the *fan* from one use's curve to the other's; the two fans are
///    zipped into curve triangles (fixed blends where the fans match, variable ones where
///    they do not).
///  - Wide blends (eq. 7.2): a fan holds extra growth curves between its two curves, spread
///    by angle, so that the blend's outer faces are near the local mesh size and no blend
///    sector is wider than `maxSectorDeg`.
///  - Vertex blends: around a vertex with three or more curves, the polygon left by the
///    fans of its edge blends, triangulated by ear clipping of the curves' directions.
///
/// Orientation: curve triangles are counter-clockwise seen from the layers' side, like
/// the face uses, so that every cell's tets are positive for good geometry and a quad shared
/// by two curve triangles is traversed in opposite directions.

#include <array>
#include <functional>
#include <map>
#include <utility>
#include <vector>

#include "common/Vec.h"
#include "layers/GrowthCurve.h"
#include "layers/MeshFaceUse.h"
#include "mesh/Mesh.h"

namespace galm::layers {

/// What a curve triangle stands for.
enum class ConstructKind {
  Prism,        ///< the prism stack of a layered mesh face use
  EdgeBlend,    ///< part of the blend strip across a mesh edge
  VertexBlend,  ///< part of the blend around a mesh vertex
};

/// Three growth curves whose column is one construct of the layer mesh.
struct CurveTriangle {
  std::array<int, 3> curves{};  ///< counter-clockwise seen from the layers' side
  ConstructKind kind = ConstructKind::Prism;  ///< prism stack or blend
  int region = -1;  ///< model region the column lies in
  int face = -1;    ///< model face of the (first) face use it comes from, for messages
};

/// Options of the blends.
struct BlendOptions {
  /// Largest angle between consecutive curves of a fan (degrees): wider gaps get extra
  /// growth curves. 180 turns angle-driven extra curves off.
  double maxSectorDeg = 60.0;
  bool extraCurves = true;  ///< add the extra curves of eq. 7.2 at all
};

/// A layered mesh face use as the blend construction sees it.
struct UseColumn {
  MeshFaceUse use;              ///< the mesh face use
  std::array<mesh::Entity, 3> vertices;  ///< counter-clockwise seen from the layers' side
  std::array<int, 3> curves{};  ///< its curve at each of those vertices
  int region = -1;              ///< model region the layers grow into
  int face = -1;                ///< model face
};

/// Makes an extra blend curve at `vertex` (its base) with unit direction `direction`, in
/// the region, with the layer stack of curve `like`; returns its index in the curve list.
using MakeBlendCurve = std::function<int(mesh::Entity vertex, const Vec3& direction, int like)>;

/// Blend construction over the curves of a layered surface.
struct BlendResult {
  std::vector<CurveTriangle> triangles;  ///< blend triangles (edge and vertex blends)
  int edgeBlends = 0;    ///< mesh edges with a blend strip
  int vertexBlends = 0;  ///< vertices with a vertex blend polygon
  int blendCurves = 0;   ///< extra curves made through `make`
  /// Vertices whose blend polygon could not be triangulated (left open: the caller fails).
  std::vector<mesh::Entity> untriangulated;
};

/// Builds the blends between the columns of `uses` (which must list every layered mesh face
/// use). `direction[c]` is the unit growth direction of curve c (also for curves without
/// layers); curves with no layers get no fans. `make` adds extra curves (and must extend
/// `direction`, which is read again afterwards).
BlendResult buildBlends(const mesh::Mesh& mesh, const std::vector<UseColumn>& uses,
                        const std::vector<GrowthCurve>& curves, std::vector<Vec3>& direction,
                        const MakeBlendCurve& make, const BlendOptions& options = {});

/// The triangulation of a polygon of curves around one vertex (all with the same base) by
/// ear clipping on their unit directions: ears with det(d_prev, d_i, d_next) > 0 that hold no
/// other direction, the most open ear first. Returns fewer than n - 2 triangles if the
/// polygon cannot be triangulated so (the caller treats that as an error).
std::vector<std::array<int, 3>> triangulateCurvePolygon(const std::vector<int>& polygon,
                                                        const std::vector<Vec3>& direction);

}  // namespace galm::layers
