#pragma once
/// \file FirstHeights.h
/// The first layer height at wall vertices measured from a mesh alone, independent of the
/// layer code (issue 17's metric): shared by the junction tests on built and real models.
#include <cmath>
#include <set>

#include "layers/BoundaryCurves.h"
#include "mesh/Mesh.h"
#include "model/Model.h"

namespace galm::firstheights {

/// True if model entity `on` lies in the closure of one of the `layered` faces.
inline bool onLayeredClosure(const model::Model& m, EntityId on, const std::set<int>& layered) {
  for (int f : layered)
    if (layers::inClosureOfFace(m, on, f)) return true;
  return false;
}

/// Counts of wall vertices and of those with the first height within 20%.
struct FirstHeights {
  int junctionVertices = 0, junctionWithin = 0;
  int wallVertices = 0, wallWithin = 0;
};
/// The user's metric, from the mesh alone: for every vertex on the closure of the layered
/// faces, the distance to its nearest edge-connected vertex off that closure (its first
/// layer height), against `first`; counted apart for the vertices on a model edge between a
/// layered face and one without layers (the junctions).
inline FirstHeights measure(const mesh::Mesh& mesh, const model::Model& m, const std::set<int>& layered,
                     double first) {
  FirstHeights out;
  for (mesh::Entity v : mesh.entities(0)) {
    const EntityId on = mesh.classification(v);
    if (!onLayeredClosure(m, on, layered)) continue;
    bool junction = false;
    if (on.dim == 1)
      for (int f : m.upward(on)) junction = junction || !layered.count(f);
    double nearest = INFINITY;
    for (mesh::Entity e : mesh.up(v)) {
      for (mesh::Entity w : mesh.vertices(e)) {
        if (w == v || onLayeredClosure(m, mesh.classification(w), layered)) continue;
        nearest = std::min(nearest, (mesh.point(w) - mesh.point(v)).norm());
      }
    }
    const bool within = std::abs(nearest - first) <= 0.2 * first;
    ++out.wallVertices;
    out.wallWithin += within;
    if (junction) ++out.junctionVertices, out.junctionWithin += within;
  }
  return out;
}

}  // namespace galm::firstheights
