#pragma once
/// \file StarVertices.h
/// The star configuration (thesis 12.2.5): a vertex strictly between the two walls that is
/// on no path, in the middle of a lateral quad of a column (the quad's diagonal split in
/// two). It keeps the columns on both sides of the quad from being stacks of wedges. The
/// thesis splits the four edges of the star into six diagonal "triangles" and converts each
/// to zigzag, which leaves a vertex of high degree and large angles in the middle of the
/// quad; here the vertex is collapsed (A.5) onto a corner of the quad, which gives the
/// regular quad back, and its columns are rebuilt like the others.

#include "mesh/Mesh.h"
#include "thin/OppositeVertices.h"

namespace galm::thin {

/// Collapses every region vertex whose neighbours all lie on the walls (a section one
/// element thick), that is on no path of `search`, and that touches the start vertex of a
/// deficient path, onto its closest neighbour for which the collapse is valid (A.5).
/// Returns the number of vertices removed; `search` is stale if it is not 0.
int collapseStarVertices(mesh::Mesh& mesh, const OppositeSearch& search, int through);

}  // namespace galm::thin
