#pragma once
/// \file GmshNodes.h
/// Copying the nodes of one Gmsh entity into a galm mesh (private to src/surface: it is
/// called inside a GmshSession).

#include <vector>

#include "mesh/Mesh.h"

namespace galm::surface {

/// Creates a mesh vertex for every node Gmsh classifies on entity (dim, gmshTag), classified
/// on `on` with the node's parametric coordinates there, and records it in
/// vertexOfNode[nodeTag] (grown as needed).
void copyEntityNodes(int dim, int gmshTag, EntityId on, mesh::Mesh& mesh,
                     std::vector<mesh::Entity>& vertexOfNode);

}  // namespace galm::surface
