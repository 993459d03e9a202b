#include "thin/StarVertices.h"

#include <algorithm>
#include <set>
#include <vector>

#include "mesh/Modify.h"
#include "thin/ThinTopology.h"

namespace galm::thin {

using mesh::Entity;
using mesh::Mesh;

int collapseStarVertices(Mesh& mesh, const OppositeSearch& search, int through) {
  std::set<Entity> onPath, deficientStart;
  for (const OppositeVertex& ov : search.vertices) {
    onPath.insert(ov.path.begin(), ov.path.end());
    if (ov.deficient(through)) deficientStart.insert(ov.vertex);
  }
  // Candidates first (the mesh changes as they go), in index order: deterministic.
  std::vector<Entity> stars;
  for (Entity v : mesh.entities(0)) {
    if (mesh.classification(v).dim != 3 || onPath.count(v)) continue;
    bool walls = true, touchesDeficient = false;
    for (Entity e : mesh.up(v)) {
      Entity u = otherVertex(mesh, e, v);
      walls &= mesh.classification(u).dim < 3;
      touchesDeficient |= deficientStart.count(u) > 0;
    }
    if (walls && touchesDeficient) stars.push_back(v);
  }
  int removed = 0;
  for (Entity v : stars) {
    if (!mesh.alive(v)) continue;
    // Closest neighbour first (ties by index): a star's centre goes back onto a corner of
    // its quad, not across the column to the apex of a tet.
    std::vector<std::pair<double, Entity>> targets;
    for (Entity e : mesh.up(v)) {
      Entity u = otherVertex(mesh, e, v);
      targets.push_back({(mesh.point(u) - mesh.point(v)).squaredNorm(), u});
    }
    std::sort(targets.begin(), targets.end());
    for (const auto& [d, u] : targets) {
      Entity e = mesh.findEdge(v, u);
      if (e.valid() && mesh::collapseEdge(mesh, e, v)) {
        ++removed;
        break;
      }
    }
  }
  return removed;
}

}  // namespace galm::thin
