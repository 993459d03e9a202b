#pragma once
/// \file Thicken.h
/// The thin-section method end to end (thesis ch. 11-13): detection of deficient paths,
/// refinement through the thickness, and the measures before and after that `galm
/// thicken` and `galm mesh` report.

#include <functional>
#include <string>
#include <vector>

#include "common/Thresholds.h"
#include "common/Log.h"
#include "mesh/Mesh.h"
#include "model/Model.h"
#include "thin/OppositeVertices.h"
#include "thin/QualitySwaps.h"
#include "thin/StackedWedges.h"
#include "thin/ThinBodyRemesh.h"

namespace galm::thin {

/// Options of `thicken`.
struct ThickenOptions {
  int through = 4;         ///< elements wanted through the thickness
  double wallRatio = 1.0;  ///< node clustering towards the walls (1: equidistributed)
  double alphaDeg = 15.0;  ///< opposite-face angle tolerance of the forward search
  std::vector<int> faces;  ///< reference model faces (empty: every face)
  /// 13.2 quality swaps around tets whose largest dihedral exceeds this (degrees; 180: off).
  double swapAboveDeg = kSwapDihedralDeg;
  /// TetGen refills beside a rebuilt body's side strips on the cavity's canonical copy
  /// (volume::VolumeOptions::scaleInvariant).
  bool scaleInvariant = true;
  /// Tets that must stay as they are (boundary-layer tets). Regions that hold any are not
  /// rebuilt, nor bodies whose rebuild would change their faces; where there are any, the
  /// column method and the quality swaps (which change tets anywhere) are not run, and the
  /// smoothing never moves their vertices.
  std::function<bool(mesh::Entity tet)> isFixed;
};

/// Thickness and quality measures of a mesh.
struct ThicknessStats {
  int startVertices = 0;   ///< (boundary vertex, face) pairs searched
  int withOpposite = 0;    ///< pairs with an opposite vertex
  int deficient = 0;       ///< pairs whose shortest path has fewer than N edges
  int minThrough = 0;      ///< smallest shortest-path length over pairs with an opposite
  int tets = 0;            ///< tets in the mesh
  double maxDihedral = 0;  ///< largest dihedral angle (degrees)
  double p999Dihedral = 0; ///< 99.9th percentile of the tets' largest dihedral angles
  double fractionUnder170 = 0;  ///< fraction of tets whose largest dihedral is < 170 deg
};

/// A deficient path left after the refinement, with why.
struct RemainingPath {
  int vertex = -1;      ///< mesh vertex index of M_v
  Vec3 point;           ///< its location
  int face = -1;        ///< reference model face
  int shortest = 0;     ///< edges of its shortest path
  EntityId vertexOn;    ///< the model entity M_v is classified on
  EntityId pathOn;      ///< the model entity its shortest path runs on (Def. 11.3)
  std::string reason;   ///< why it was not refined
};

/// What `thicken` did.
struct ThickenReport {
  int through = 0;                       ///< N requested
  ThicknessStats before, after;          ///< measures of the input and of the result
  std::vector<BodyRemesh> bodies;        ///< regions thin everywhere, rebuilt whole
  StackResult refinement;                ///< what the column refinement did elsewhere
  bool columnsBesideLayers = false;      ///< the column method was not run (boundary layers)
  QualityResult quality;                 ///< the 13.2 quality swaps
  std::vector<RemainingPath> remaining;  ///< deficient paths left
  /// Edges split along deficient paths after the refinement (PathSplits.h): beside the thin
  /// walls cut out of thick regions, or where thin-wall layers meet at junctions and corners.
  int pathSplits = 0;
  double seconds = 0;                    ///< wall time
};

/// Sets the parameters of vertices on model edges and faces where they do not give the
/// vertex's location (MSH files may carry none), by closest-point projection. Returns how
/// many were set.
int repairParameters(mesh::Mesh& mesh, const model::Model& model);

/// Measures a mesh: the opposite vertex search and the dihedral angles.
ThicknessStats measureThickness(const mesh::Mesh& mesh, const model::Model& model,
                                const ThickenOptions& options, OppositeSearch* search = nullptr);

/// Refines `mesh` so that thin sections get `options.through` elements through their
/// thickness. The mesh stays valid; throws Error(Meshing) if the result fails verify().
ThickenReport thicken(mesh::Mesh& mesh, const model::Model& model, const ThickenOptions& options,
                      const Logger& log = Logger());

/// The report as JSON.
std::string toJson(const ThickenReport& report);
/// The report as text lines for the terminal.
std::string toText(const ThickenReport& report);

}  // namespace galm::thin
