#pragma once
/// \file SurfaceCheck.h
/// Checks of the surface mesh before the volume fill: Gmsh can produce, on coarse meshes of
/// small or narrow faces, triangles of two model faces that share an edge which is not on a
/// model edge (the faces' meshes touch across a chord). Such a surface is not a valid
/// boundary (Def. 3.9); the faces involved are meshed again finer.

#include <set>

#include "mesh/Mesh.h"

namespace galm::driver {

/// Model faces whose triangles break topological compatibility: a mesh edge classified on
/// a model face must bound exactly two triangles, both on that face. Returns the tags of
/// every model face that has a triangle on such an edge.
std::set<int> facesWithIncompatibleTriangles(const mesh::Mesh& mesh);

}  // namespace galm::driver
