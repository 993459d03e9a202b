#pragma once
/// \file CgnsWriter.h
/// CGNS output through libcgns (Debian's libcgns-dev, HDF5 files): one base, one
/// unstructured zone; grid coordinates; an element section per volume kind (TETRA_4,
/// PENTA_6, PYRA_5) and per boundary model face (TRI_3, QUAD_4); a boundary condition per
/// boundary model face (FaceCenter, an element list), typed by a family of the face's name
/// (CgnsNames::kinds); and each model region a family, with a zone
/// subregion listing its cells. CGNS's node orders are galm's (SIDS: the base of a PENTA_6
/// and a PYRA_5 has its right-hand normal toward the top or apex).

#include <map>
#include <string>
#include <vector>

#include "io/BoundaryNames.h"
#include "mesh/Mesh.h"

namespace galm::io {

/// Names and types of the boundary and the regions (as for OpenFOAM's patches).
struct CgnsNames {
  std::vector<std::string> faceNames;    ///< by model face tag (missing or empty: face_<tag>)
  std::vector<std::string> regionNames;  ///< by model region tag (missing or empty: region_<tag>)
  /// Kinds by model face, as their families' BC types: BCWall, BCSymmetryPlane, BCInflow,
  /// BCOutflow, BCFarfield; BCTypeNull for faces not listed.
  std::map<int, BoundaryKind> kinds;
};

/// Writes `mesh` to `path` as CGNS, through a temporary file renamed on success. Throws
/// Error(Input) naming the file and libcgns's message if it cannot be written.
void writeCgns(const mesh::Mesh& mesh, const CgnsNames& names, const std::string& path);

}  // namespace galm::io
