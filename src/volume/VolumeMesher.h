#pragma once
/// \file VolumeMesher.h
/// The volume fill: TetGen tetrahedralises the cavity bounded by the triangles classified on
/// model faces, keeping that boundary triangulation exactly (no Steiner points on model
/// faces: switch Y), and every tet is classified on its model region by a flood fill from
/// the boundary triangles' face uses, so several regions, interfaces and embedded faces
/// need no seed points.

#include <array>
#include <string>
#include <vector>

#include "common/Log.h"
#include "mesh/Mesh.h"
#include "volume/FlatTriangles.h"
#include "volume/SliverRemoval.h"
#include "volume/VertexImprovement.h"

namespace galm::volume {

/// Options of the volume fill (TetGen switches in brackets).
struct VolumeOptions {
  /// TetGen fills the cavity's canonical copy, scaled to the canonical size and rounded,
  /// and the fill's repairs run in that frame (common/Normalise.h, CanonicalFrame.h), as
  /// SurfaceOptions::scaleInvariant does for Gmsh. On by default.
  bool scaleInvariant = true;
  double maxRadiusEdgeRatio = 1.5;  ///< quality bound on circumradius / shortest edge [q]; 0: off
  double minDihedralDeg = 10.0;     ///< quality bound on the smallest dihedral angle [q/..]
  double maxVolume = 0.0;           ///< largest tet volume [a]; 0: none (grade from boundary)
  int maxSteinerPoints = -1;        ///< bound on added interior points [S]; -1: unlimited
  bool verbose = false;             ///< TetGen's own output on stdout (else quiet [Q])
  FlatTriangleOptions flatTriangles;  ///< repair of flat boundary triangles before TetGen
  SliverOptions slivers;            ///< local reconnection around bad tets after TetGen
  VertexImprovementOptions vertices;  ///< interior vertices moved and inserted at folded tets
  /// Non-empty: also write TetGen's input here, in TetGen's own files `<base>.node` and
  /// `<base>.poly`, as TetGen gets it (with scaleInvariant, the cavity's canonical copy:
  /// scaled to a diagonal of 100), for benchmarks and bug reports: `tetgen` with the
  /// switches the progress line gives, on `<base>.poly`, makes the fill's tets.
  std::string dumpInput;
};

/// For each model face tag, the region bounded by its -1 use (index 0) and by its +1 use
/// (index 1); -1 where that use bounds no region.
using FaceRegions = std::vector<std::array<int, 2>>;

/// A triangle bounding the cavity to fill: the model region on each side of its
/// right-hand normal (its stored vertex order), -1 where that side is outside every region
/// or already meshed (a boundary layer tet).
struct CavityFace {
  mesh::Entity face;  ///< the mesh triangle
  int below = -1;     ///< region on the side opposite the normal
  int above = -1;     ///< region on the side the normal points to
};

/// Fills the cavity bounded by `faces` with tets classified on the regions, flooded from
/// the faces' sides, keeping those triangles exactly: TetGen sees only their vertices, so
/// vertices and tets already in the mesh (boundary layers) stay as they are. Tets on a -1
/// side are discarded. Sliver removal and vertex improvement then change only the new
/// tets (the layers' prisms are kept as built). Throws Error(Meshing) if TetGen fails.
void fillCavity(mesh::Mesh& mesh, const std::vector<CavityFace>& faces,
                const VolumeOptions& options, const Logger& log = Logger());

/// The cavity faces of a mesh without tets: every triangle classified on a model face,
/// with the regions of its face's uses.
std::vector<CavityFace> modelCavityFaces(const mesh::Mesh& mesh, const FaceRegions& faceRegions);

/// Repairs the flat triangles on model faces of a mesh without tets (see FlatTriangles.h),
/// logging what it did: run before boundary layers grow, so that they grow from (and the
/// fill later meets) triangles without a corner near 180 degrees, while every triangle
/// may still change.
void repairFlatSurfaceTriangles(mesh::Mesh& mesh, const FaceRegions& faceRegions,
                                const VolumeOptions& options, const Logger& log = Logger());

/// Fills the regions bounded by `mesh`'s triangles with tets classified on model regions;
/// interior vertices, edges and faces are classified on their region. Tets outside every
/// region are discarded. The boundary triangles are unchanged. Throws Error(Meshing) if
/// TetGen fails (e.g. the surface mesh intersects itself), naming the cause.
void fillVolume(mesh::Mesh& mesh, const FaceRegions& faceRegions, const VolumeOptions& options,
                const Logger& log = Logger());

}  // namespace galm::volume
