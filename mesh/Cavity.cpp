#include "mesh/Modify.h"

#include <vector>

namespace galm::mesh {

void removeCavity(Mesh& m, std::span<const Entity> regions) {
  std::vector<Entity> faces, edges, vertices;
  for (Entity t : regions) {
    for (Entity f : m.downs(t)) faces.push_back(f);
    m.destroy(t);
  }
  // Down one dimension at a time: an entity is inside the cavity if nothing uses it now
  // and it is not on the model boundary (those are the cavity's own boundary).
  for (Entity f : faces) {
    if (!m.alive(f) || !m.up(f).empty() || m.classification(f).dim != 3) continue;
    for (Entity e : m.downs(f)) edges.push_back(e);
    m.destroy(f);
  }
  for (Entity e : edges) {
    if (!m.alive(e) || !m.up(e).empty() || m.classification(e).dim != 3) continue;
    for (int i = 0; i < 2; ++i) vertices.push_back(m.down(e, i));
    m.destroy(e);
  }
  for (Entity v : vertices)
    if (m.alive(v) && m.up(v).empty() && m.classification(v).dim == 3) m.destroy(v);
}

}  // namespace galm::mesh
