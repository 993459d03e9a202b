#pragma once
/// \file FoamWriter.h
/// OpenFOAM's polyMesh (`constant/polyMesh/points, faces, owner, neighbour, boundary` in a
/// case folder, ASCII): every volume element a cell; the internal faces first, in
/// upper-triangular order (by owner, then neighbour, owner < neighbour), each with its
/// normal pointing out of its owner; then the boundary faces grouped in one patch per
/// model face on the domain's boundary. Faces between two regions are internal; each
/// region's cells are a cell zone (`cellZones`, named after the region).

#include <map>
#include <string>
#include <vector>

#include "io/BoundaryNames.h"
#include "mesh/Mesh.h"

namespace galm::io {

/// What the patches are called and what they are.
struct FoamPatches {
  std::vector<std::string> faceNames;    ///< by model face tag (missing or empty: face_<tag>)
  std::vector<std::string> regionNames;  ///< by model region tag (missing or empty: region_<tag>)
  /// Kinds by model face: `wall` and `symmetry` patches; the others (and faces not listed)
  /// are `patch`es, in the group of their kind's word (inflow, outflow, farfield).
  std::map<int, BoundaryKind> kinds;
};

/// Writes `mesh` as the polyMesh of the case folder `caseDir` (made if missing, with a
/// minimal `system/` controlDict, fvSchemes and fvSolution where it has none, so that
/// OpenFOAM's utilities run on it).
/// The polyMesh is written into a temporary folder renamed into place on success. Throws
/// Error(Input) if it cannot be written, Error(Meshing) if a boundary face lies on no model
/// face.
void writeFoam(const mesh::Mesh& mesh, const FoamPatches& patches, const std::string& caseDir);

}  // namespace galm::io
