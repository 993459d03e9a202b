#include "layers/MeshFaceUse.h"

#include "mesh/Quality.h"

namespace galm::layers {

Vec3 normalOf(const mesh::Mesh& mesh, MeshFaceUse use) {
  auto v = mesh.vertices(use.face);
  return double(use.side) * mesh::triangleNormal(mesh.point(v[0]), mesh.point(v[1]), mesh.point(v[2]));
}

}  // namespace galm::layers
