#include "driver/SurfaceCheck.h"

namespace galm::driver {

std::set<int> facesWithIncompatibleTriangles(const mesh::Mesh& m) {
  std::set<int> faces;
  for (mesh::Entity e : m.entities(1)) {
    EntityId on = m.classification(e);
    if (on.dim != 2) continue;
    int onFace = 0;
    bool bad = false;
    for (mesh::Entity f : m.up(e)) {
      EntityId fo = m.classification(f);
      if (fo.dim != 2) continue;  // interior faces of a volume mesh
      if (fo == on) ++onFace;
      else bad = true;
    }
    if (!bad && onFace == 2) continue;
    for (mesh::Entity f : m.up(e))
      if (m.classification(f).dim == 2) faces.insert(m.classification(f).tag);
  }
  return faces;
}

}  // namespace galm::driver
