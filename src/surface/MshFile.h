#pragma once
/// \file MshFile.h
/// Gmsh MSH 4.1 files, written and read through the Gmsh API itself (no hand-written MSH
/// code): one discrete entity per model entity used by the mesh (tag = model tag + 1), and
/// one physical group per model face and per model region, named after the CAD names.

#include <string>
#include <vector>

#include "mesh/Mesh.h"

namespace galm::surface {

/// Names of the physical groups: per model face tag and per model region tag. Empty or
/// missing names become "face_<tag>" and "region_<tag>".
struct PhysicalNames {
  std::vector<std::string> faces;    ///< by model face tag
  std::vector<std::string> regions;  ///< by model region tag
};

/// Writes `mesh` as MSH 4.1 (ASCII) to `path` via a temporary file renamed on success:
/// nodes with their classification and parameters, triangles on model faces, tets (prisms,
/// pyramids) in model regions, with physical groups. Throws Error on failure.
void writeMsh(const mesh::Mesh& mesh, const PhysicalNames& names, const std::string& path);

/// A mesh read back from an MSH file, with its physical group names.
struct MshContents {
  mesh::Mesh mesh;                  ///< entities classified on EntityId{dim, gmshTag - 1}
  PhysicalNames names;              ///< names of the physical groups found, by tag - 1
};

/// Reads an MSH file (any version Gmsh reads) into a mesh: vertices, triangles, tets, prisms,
/// pyramids. Throws Error(Input) naming the file if it is missing or cannot be read.
MshContents readMsh(const std::string& path);

}  // namespace galm::surface
