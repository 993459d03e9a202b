// Edge swaps around the tets with the largest dihedral angles (thesis 13.2).

#include "thin/QualitySwaps.h"

#include <algorithm>

#include "mesh/Modify.h"
#include "mesh/Quality.h"

namespace galm::thin {

QualityResult swapLargeDihedrals(mesh::Mesh& mesh, double thresholdDeg, int passes) {
  QualityResult out;
  for (int pass = 0; pass < passes; ++pass) {
    // The tets over the threshold, worst first (ties by index: deterministic).
    std::vector<std::pair<double, mesh::Entity>> bad;
    for (mesh::Entity t : mesh.entities(3)) {
      mesh::EntityList v = mesh.vertices(t);
      double a = mesh::tetMaxDihedralAngle(mesh.point(v[0]), mesh.point(v[1]), mesh.point(v[2]), mesh.point(v[3]));
      if (a > thresholdDeg) bad.push_back({-a, t});
    }
    if (pass == 0) out.candidates = int(bad.size());
    std::sort(bad.begin(), bad.end());
    int swapped = 0;
    for (auto& [angle, t] : bad) {
      if (!mesh.alive(t) || t.topo != mesh::Topo::Tet) continue;
      // The tet's edges, as vertex pairs (a swap destroys the tet and its edges): the first
      // that swaps ends the tet's turn.
      mesh::EntityList v = mesh.vertices(t);
      auto swapOne = [&] {
        for (int i = 0; i < 4; ++i)
          for (int j = i + 1; j < 4; ++j) {
            mesh::Entity e = mesh.findEdge(v[i], v[j]);
            if (!e.valid() || mesh.classification(e).dim < 2) continue;
            mesh::ModifyOptions o;
            o.swapRequiresImprovement = true;
            if (mesh::swapEdge(mesh, e, o)) return true;
          }
        return false;
      };
      swapped += swapOne();
    }
    out.swaps += swapped;
    if (swapped == 0) break;
  }
  return out;
}

}  // namespace galm::thin
