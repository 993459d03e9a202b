#pragma once
/// \file GmshNodes.h
/// Copying the nodes of one Gmsh entity into a galm mesh (private to src/surface: it is
/// called inside a GmshSession).

#include <vector>

#include "mesh/Mesh.h"
#include "model/Scaled.h"

namespace galm::surface {

/// Creates a mesh vertex for every node Gmsh classifies on entity (dim, gmshTag), classified
/// on `on` with the node's parametric coordinates there, and records it in
/// vertexOfNode[nodeTag] (grown as needed). Gmsh's entities are in the coordinates of
/// `scaled` (null: the model's own): points and parameters are mapped back to the model's.
void copyEntityNodes(int dim, int gmshTag, EntityId on, mesh::Mesh& mesh,
                     std::vector<mesh::Entity>& vertexOfNode,
                     const model::ScaledShape* scaled = nullptr);

}  // namespace galm::surface
