#pragma once
// Meshes with mixed cells for the tests of the hybrid layers and the solver writers: one
// cell of a kind, and a check for overlapping cells (HybridCube.h: a hybrid layer mesh).
#include <map>
#include <span>
#include <vector>

#include "mesh/Mesh.h"
#include "mesh/Topology.h"

namespace galm::testing {

// One cell of topology t on `corners` (in region 0), its faces on model faces 0, 1, ... in
// the cell's face order.
inline mesh::Mesh oneCell(mesh::Topo t, const std::vector<Vec3>& corners) {
  mesh::Mesh m;
  std::vector<mesh::Entity> v;
  for (const Vec3& x : corners) v.push_back(m.createVertex(x, EntityId{3, 0}));
  const mesh::Entity c = m.buildEntity(t, EntityId{3, 0}, v);
  int tag = 0;
  for (mesh::Entity f : m.downs(c)) m.reclassify(f, EntityId{2, tag++});
  return m;
}

// Interior faces that both their cells traverse the same way (in their local, outward
// face order): cells overlapping there. verify() sees positive cells and faces shared by
// two; this sees a cell on the wrong side of a face.
inline int facesUsedTheSameWay(const mesh::Mesh& m) {
  std::map<mesh::Entity, int> use;
  for (mesh::Entity cell : m.entities(3)) {
    const mesh::EntityList cv = m.vertices(cell);
    for (int i = 0; i < mesh::downCountOf(cell.topo); ++i) {
      const mesh::Entity f = m.downs(cell)[i];
      const std::span<const int8_t> local = mesh::downVerticesOf(cell.topo, i);
      const mesh::EntityList fv = m.vertices(f);
      const size_t n = local.size();
      size_t at = 0;
      while (at < n && fv[at] != cv[local[0]]) ++at;
      use[f] += fv[(at + 1) % n] == cv[local[1]] ? 1 : -1;
    }
  }
  int same = 0;
  for (const auto& [f, u] : use) same += m.up(f).size() == 2 && u != 0;
  return same;
}

}  // namespace galm::testing
