#pragma once
/// \file OppositeMatching.h
/// Matching the two walls where the opposite vertices of an edge's ends have no edge
/// between them but one vertex between them on the opposite wall (the V configuration of
/// 12.2.4, seen from its wide end). The thesis splits the diagonals of the V; here the
/// edge itself is split (A.1) above that vertex, which gives the two columns on it their
/// opposite faces (13.1.2's matching of opposite edges, by a split instead of a swap).

#include "mesh/Mesh.h"
#include "model/Model.h"
#include "thin/OppositeVertices.h"

namespace galm::thin {

/// Splits every wall edge in the V configuration (both ends deficient, their opposite
/// vertices on one face with a common neighbour between them) above that neighbour, and
/// adds the new vertex to `search` with the neighbour as its opposite vertex. Returns the
/// number of edges split.
int splitForOppositeEdges(mesh::Mesh& mesh, const model::Model& model, OppositeSearch& search,
                          int through);

}  // namespace galm::thin
