#pragma once
/// \file MshFile.h
/// Gmsh MSH 4.1 files: written by galm (MshWriter.cpp), read through the Gmsh API (any
/// version Gmsh reads). One discrete entity per model entity used by the mesh (tag = model
/// tag + 1), and one physical group per model face and per model region, named after the
/// CAD names.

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

/// How writeMsh encodes numbers: binary (the default: fast and exact) or text.
enum class MshEncoding { Binary, Ascii };

/// Writes `mesh` as MSH 4.1 to `path` via a temporary file renamed on success: the
/// $Entities section (one discrete entity per model entity used by the mesh, tag = model
/// tag + 1, with its bounding box and physical group), nodes with their classification and
/// parameters, points on model vertices, edges on model edges, triangles on model faces,
/// tets (prisms, pyramids) in model regions, and the physical groups' names. With a
/// non-empty `layerOfTet` (the boundary layer index of each tet, by tet index, -1 for
/// others) the file also has an $ElementData block named "layer" with one value per volume
/// element (-1 where there is no layer); `layerOfPrism` (by prism index: a hybrid mesh's
/// prism cells) adds the prisms' layers. A non-empty `modelPath` (the CAD file the mesh was
/// made from) is recorded in a $GalmModel section at the end, which other MSH readers skip
/// as the format allows for unknown sections. Written by galm itself (Gmsh's writer would
/// need a copy of the mesh in Gmsh and rebuilds its node cache per entity), in parallel
/// chunks joined in order, so the bytes do not depend on the thread count. Throws Error on
/// failure.
void writeMsh(const mesh::Mesh& mesh, const PhysicalNames& names, const std::string& path,
              const std::vector<int>& layerOfTet = {}, const std::string& modelPath = {},
              const std::vector<int>& layerOfPrism = {}, MshEncoding encoding = MshEncoding::Binary);

/// A mesh read back from an MSH file, with its physical group names.
struct MshContents {
  mesh::Mesh mesh;                  ///< entities classified on EntityId{dim, gmshTag - 1}
  PhysicalNames names;              ///< names of the physical groups found, by tag - 1
  /// The file's "layer" element data by tet index of `mesh` (-1 for tets without a value);
  /// empty if the file has no such data.
  std::vector<int> layerOfTet;
  /// The same for the prism cells of a hybrid mesh, by prism index (empty without prisms).
  std::vector<int> layerOfPrism;
  /// The CAD file recorded by writeMsh (empty if the file records none).
  std::string modelPath;
};

/// Reads an MSH file (any version Gmsh reads) into a mesh: vertices, triangles, quads, tets,
/// prisms, pyramids. Throws Error(Input) naming the file if it is missing or cannot be read.
MshContents readMsh(const std::string& path);

}  // namespace galm::surface
