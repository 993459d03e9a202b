#pragma once
/// \file Su2Writer.h
/// SU2's native mesh format (.su2, ASCII): NDIME, NELEM with the volume elements (VTK type
/// ids and node orders, VtkCells.h), NPOIN, and NMARK with a marker per model face on the
/// domain's boundary, its tag the face's name. Faces between two regions are inside the
/// domain and have no marker. Numbering is 0-based, in galm's index order.

#include <string>
#include <vector>

#include "mesh/Mesh.h"

namespace galm::io {

/// Writes `mesh` to `path` as SU2 native, through a temporary file renamed on success
/// (common/AtomicFile.h). `faceNames` by model face tag names the markers (missing or
/// empty: "face_<tag>"). Throws Error(Input) if the file cannot be written.
void writeSu2(const mesh::Mesh& mesh, const std::vector<std::string>& faceNames, const std::string& path);

}  // namespace galm::io
