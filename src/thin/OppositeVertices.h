#pragma once
/// \file OppositeVertices.h
/// Thin sections as deficiencies of a mesh (thesis ch. 11): for each boundary vertex and
/// each model face in its closure, the opposite vertex on the opposite model face and the
/// shortest edge path to it, found by the forward search (11.2.1), the boundary search
/// (11.2.2), the reverse search (11.2.3) and the neighbour completion rule. A path with
/// fewer edges than requested is a deficient path (Def. 11.2).

#include <optional>
#include <vector>

#include "mesh/Mesh.h"
#include "model/Model.h"

namespace galm::thin {

/// Options of the opposite vertex search.
struct OppositeOptions {
  int through = 4;           ///< N_t: edges wanted through the thickness
  double alphaDeg = 15.0;    ///< opposite-face angle tolerance alpha (thesis: pi / 12)
  int maxBoundarySteps = 200;  ///< bound on the boundary search's descent
  int maxRetries = 3;        ///< forward searches repeated when the boundary search is spurious
  /// Only vertices on these model faces are start vertices (empty: every face).
  std::vector<int> faces;
};

/// The opposite vertex of one boundary vertex with respect to one model face (Def. 11.3).
struct OppositeVertex {
  mesh::Entity vertex;            ///< M_v, the start vertex on the closure of `face`
  int face = -1;                  ///< G_f, the reference model face
  /// The model region searched (a face between two regions has an entry for each; -1 for a
  /// face that bounds one region or none).
  int region = -1;
  mesh::Entity opposite;          ///< M_p (invalid: no opposite vertex)
  int oppositeFace = -1;          ///< G_p, the opposite model face
  std::vector<mesh::Entity> path; ///< vertices from M_v to M_p along mesh edges
  EntityId pathEntity;            ///< the model entity every path edge is classified on
  int shortest = 0;               ///< edges of the shortest edge path (<= path.size() - 1)
  bool completed = false;         ///< found by the neighbour completion rule
  /// True if the shortest edge path has fewer edges than requested (a deficient path).
  bool deficient(int through) const { return opposite.valid() && shortest < through; }
};

/// What the search found, in deterministic order (by vertex index, face, then region).
struct OppositeSearch {
  std::vector<OppositeVertex> vertices;  ///< one entry per (boundary vertex, face) pair searched
  int withOpposite = 0;                  ///< entries with an opposite vertex
  int deficient = 0;                     ///< entries whose shortest path is deficient
  int completed = 0;                     ///< opposite vertices given by the completion rule
  /// Smallest shortest-path length over the entries with an opposite vertex (0 if none).
  int minThrough = 0;
};

/// Finds opposite vertices of the boundary vertices of a tet mesh classified on `model`.
/// Cost O(N_t) per vertex (bounded searches and a meet-in-the-middle shortest path).
OppositeSearch findOppositeVertices(const mesh::Mesh& mesh, const model::Model& model,
                                    const OppositeOptions& options);

}  // namespace galm::thin
