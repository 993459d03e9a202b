#pragma once
/// \file VolumeMesher.h
/// The volume fill: TetGen tetrahedralises the cavity bounded by the triangles classified on
/// model faces, keeping that boundary triangulation exactly (no Steiner points on model
/// faces: switch Y), and every tet is classified on its model region by a flood fill from
/// the boundary triangles' face uses, so several regions, interfaces and embedded faces
/// need no seed points.

#include <array>
#include <vector>

#include "common/Log.h"
#include "mesh/Mesh.h"
#include "volume/SliverRemoval.h"

namespace galm::volume {

/// Options of the volume fill (TetGen switches in brackets).
struct VolumeOptions {
  double maxRadiusEdgeRatio = 1.5;  ///< quality bound on circumradius / shortest edge [q]; 0: off
  double minDihedralDeg = 10.0;     ///< quality bound on the smallest dihedral angle [q/..]
  double maxVolume = 0.0;           ///< largest tet volume [a]; 0: none (grade from boundary)
  int maxSteinerPoints = -1;        ///< bound on added interior points [S]; -1: unlimited
  bool verbose = false;             ///< TetGen's own output on stdout (else quiet [Q])
  SliverOptions slivers;            ///< edge swaps around slivers after TetGen
};

/// For each model face tag, the region bounded by its -1 use (index 0) and by its +1 use
/// (index 1); -1 where that use bounds no region.
using FaceRegions = std::vector<std::array<int, 2>>;

/// Fills the regions bounded by `mesh`'s triangles with tets classified on model regions;
/// interior vertices, edges and faces are classified on their region. Tets outside every
/// region are discarded. The boundary triangles are unchanged. Throws Error(Meshing) if
/// TetGen fails (e.g. the surface mesh intersects itself), naming the cause.
void fillVolume(mesh::Mesh& mesh, const FaceRegions& faceRegions, const VolumeOptions& options,
                const Logger& log = Logger());

}  // namespace galm::volume
