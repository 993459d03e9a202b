#pragma once
// A check of volume meshes with mixed cells for the tests: overlapping cells.
#include <map>
#include <span>

#include "mesh/Mesh.h"
#include "mesh/Topology.h"

namespace galm::testing {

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
