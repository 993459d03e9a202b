// Edge swaps around the tets with the largest dihedral angles (thesis 13.2).

#include "thin/QualitySwaps.h"

#include <algorithm>
#include <cstdlib>
#include <deque>

#include "mesh/Modify.h"
#include "mesh/Quality.h"

namespace galm::thin {

QualityResult swapLargeDihedrals(mesh::Mesh& mesh, double thresholdDeg, int passes,
                                 const std::function<bool(mesh::Entity, mesh::Entity)>& allowNewEdge) {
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
            o.allowNewEdge = allowNewEdge;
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

void WallDistances::addWall(const mesh::Mesh& mesh, const std::set<int>& faces) {
  std::vector<int> d(mesh.capacity(mesh::Topo::Vertex), -1);
  std::deque<mesh::Entity> queue;
  for (mesh::Entity f : mesh.entities(2)) {
    EntityId on = mesh.classification(f);
    if (on.dim != 2 || !faces.count(on.tag)) continue;
    for (mesh::Entity v : mesh.vertices(f))
      if (d[v.index] < 0) {
        d[v.index] = 0;
        queue.push_back(v);
      }
  }
  while (!queue.empty()) {
    mesh::Entity v = queue.front();
    queue.pop_front();
    for (mesh::Entity e : mesh.up(v)) {
      mesh::Entity w = mesh.down(e, 0) == v ? mesh.down(e, 1) : mesh.down(e, 0);
      if (d[w.index] >= 0) continue;
      d[w.index] = d[v.index] + 1;
      queue.push_back(w);
    }
  }
  walls_.push_back(std::move(d));
}

bool WallDistances::keepsDistances(mesh::Entity u, mesh::Entity w) const {
  for (const std::vector<int>& d : walls_) {
    const int du = u.index < int(d.size()) ? d[u.index] : -1;
    const int dw = w.index < int(d.size()) ? d[w.index] : -1;
    if (du >= 0 && dw >= 0 && std::abs(du - dw) > 1) return false;
  }
  return true;
}

}  // namespace galm::thin
