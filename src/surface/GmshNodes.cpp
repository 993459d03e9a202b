#include "surface/GmshNodes.h"

#include <gmsh.h>

namespace galm::surface {

void copyEntityNodes(int dim, int gmshTag, EntityId on, mesh::Mesh& mesh,
                     std::vector<mesh::Entity>& vertexOfNode) {
  std::vector<size_t> nodes;
  std::vector<double> xyz, par;
  gmsh::model::mesh::getNodes(nodes, xyz, par, dim, gmshTag, false, true);
  for (size_t i = 0; i < nodes.size(); ++i) {
    Vec2 uv = Vec2::Zero();
    if (dim == 1 && par.size() == nodes.size()) uv = Vec2(par[i], 0.0);
    if (dim == 2 && par.size() == 2 * nodes.size()) uv = Vec2(par[2 * i], par[2 * i + 1]);
    if (nodes[i] >= vertexOfNode.size()) vertexOfNode.resize(nodes[i] + 1);
    vertexOfNode[nodes[i]] =
        mesh.createVertex(Vec3(xyz[3 * i], xyz[3 * i + 1], xyz[3 * i + 2]), on, uv);
  }
}

}  // namespace galm::surface
